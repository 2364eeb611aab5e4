//! Golden traces (insta) of real Soar agents at watch 1 (decisions) and watch 5
//! (phases, firings, WME changes and preferences): any change to what the kernel decides,
//! fires or prints shows up as a diff. The agents live in ../shared/soar-agents.

mod common;

use cognicell::kernel::Agent;
use cognicell::lang::load::{LoadOptions, load_file};

/// The trace of `rel` at `watch`, run with seed 1 for at most `decisions`.
fn trace(rel: &str, watch: u8, decisions: Option<u64>) -> Option<String> {
    let path = common::soar_agent(rel)?;
    let loaded = load_file(&path, &LoadOptions::default());
    assert!(!loaded.has_errors(), "{:?}", loaded.diagnostics);
    let mut a = Agent::new(1);
    let (_, problems) = a.load(&loaded);
    assert!(problems.is_empty(), "{problems:?}");
    a.tracer.watch = watch;
    a.tracer.capture();
    let reason = a.run(decisions);
    let mut t = a.tracer.take_captured();
    t.push_str(&format!(
        "\nstopped: {reason:?} after {} decisions\n",
        a.stats.decisions
    ));
    Some(t)
}

#[test]
fn water_jug_watch_1() {
    if let Some(t) = trace(
        "soar-unit/FunctionalTests_testWaterJug.soar",
        1,
        Some(20000),
    ) {
        insta::assert_snapshot!(t);
    }
}

#[test]
fn water_jug_watch_5_first_decisions() {
    // The run's length depends on its random choices (a few decisions or hundreds); the
    // first 40 show every kind of event, and watch 1 covers the whole run.
    if let Some(t) = trace("soar-unit/FunctionalTests_testWaterJug.soar", 5, Some(40)) {
        insta::assert_snapshot!(t);
    }
}

#[test]
fn towers_of_hanoi_watch_1() {
    if let Some(t) = trace(
        "soar-unit/FunctionalTests_testTowersOfHanoi.soar",
        1,
        Some(3000),
    ) {
        assert!(
            t.contains("Halted"),
            "Hanoi must halt: {}",
            &t[t.len() - 200..]
        );
        insta::assert_snapshot!(t);
    }
}

/// The first 12 decisions only: the whole run at watch 5 is some megabytes.
#[test]
fn towers_of_hanoi_watch_5_first_decisions() {
    if let Some(t) = trace(
        "soar-unit/FunctionalTests_testTowersOfHanoi.soar",
        5,
        Some(12),
    ) {
        insta::assert_snapshot!(t);
    }
}
