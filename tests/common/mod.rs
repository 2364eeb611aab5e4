//! Helpers shared by the integration tests that read `../shared/`.

use std::path::{Path, PathBuf};

/// `../shared/soar-agents/<rel>`, or `None` with a message saying why the test is skipped.
pub fn soar_agent(rel: &str) -> Option<PathBuf> {
    let p = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../shared/soar-agents")
        .join(rel);
    if p.exists() {
        Some(p)
    } else {
        eprintln!(
            "skipped: {} is absent (the Soar agents live in ../shared/soar-agents)",
            p.display()
        );
        None
    }
}
