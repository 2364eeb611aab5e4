//! File commands as typed values: what `multi-attributes`, `srand`, `decide
//! indifferent-selection`, `watch`, `learn`, `soar stop-phase` ... ask the engine to do.
//!
//! [`Directive::from_command`] checks the words of a command and says precisely what is wrong
//! with them; a command the engine does not support is an error that names it (the loader
//! may downgrade it to a warning with `--lenient`). `source`, `pushd` and `popd` are not
//! directives: the loader carries them out.

use super::ast::{Command, Span, Word};
use super::diagnostic::Diagnostic;
use serde::{Deserialize, Serialize};

/// How the decision procedure picks among indifferent candidates.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum ExplorationPolicy {
    /// The first candidate (deterministic; the conformance setting).
    First,
    /// The last candidate.
    Last,
    /// Softmax over numeric preferences.
    Softmax,
    /// Best with probability 1 − ε, otherwise uniformly random.
    EpsilonGreedy,
    /// Boltzmann with a temperature.
    Boltzmann,
    /// Uniformly random.
    Random,
}

/// How numeric-indifferent preferences for one operator combine.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum NumericIndifferentMode {
    /// Summed (Soar's default).
    Sum,
    /// Averaged.
    Avg,
}

/// `decide indifferent-selection` settings; fields left `None` are not changed.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct IndifferentSelection {
    /// The policy, if one was named.
    pub policy: Option<ExplorationPolicy>,
    /// `--epsilon N`.
    pub epsilon: Option<f64>,
    /// `--temperature N`.
    pub temperature: Option<f64>,
    /// `--numeric-indifferent-mode sum|avg`.
    pub numeric_indifferent_mode: Option<NumericIndifferentMode>,
}

/// A phase of the decision cycle (for `soar stop-phase`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Phase {
    /// Input.
    Input,
    /// Proposal (elaboration and operator proposal).
    Proposal,
    /// Decision.
    Decision,
    /// Application.
    Apply,
    /// Output.
    Output,
}

/// `chunk` / `learn` modes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum ChunkMode {
    /// Learn everywhere.
    Always,
    /// Never learn.
    Never,
    /// Only in states marked for learning.
    Only,
    /// Everywhere except states marked not to.
    Except,
}

/// What `excise` removes.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum ExciseTarget {
    /// `excise --all`.
    All,
    /// `excise --chunks`.
    Chunks,
    /// `excise --default`.
    Default,
    /// `excise --user`.
    User,
    /// `excise --task`.
    Task,
    /// `excise name ...`.
    Names(Vec<String>),
}

/// A file command the engine carries out.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Directive {
    /// `multi-attributes attr [n]`: a matching hint (cost of the attribute), default 10.
    MultiAttributes {
        /// The attribute.
        attr: String,
        /// The expected number of values.
        n: u32,
    },
    /// `srand N`: seed the random generator.
    Srand(u64),
    /// `decide indifferent-selection ...` / `indifferent-selection ...`.
    IndifferentSelection(IndifferentSelection),
    /// `max-elaborations N` / `soar max-elaborations N`.
    MaxElaborations(u32),
    /// `soar max-goal-depth N`.
    MaxGoalDepth(u32),
    /// `soar stop-phase P` / `set-stop-phase`: the phase before which a run stops.
    StopPhase(Phase),
    /// `watch N` / `trace N`: trace level 0 (none) to 5.
    Watch(u8),
    /// `learn --on|--off`.
    Learn(bool),
    /// `chunk always|never|only|except` (`--on`/`--off`).
    Chunk(ChunkMode),
    /// `echo words...`.
    Echo(String),
    /// `excise ...`.
    Excise(ExciseTarget),
    /// `output warnings on|off` / `warnings on|off`.
    OutputWarnings(bool),
    /// `output agent-writes on|off`: whether `(write)` output is shown.
    OutputAgentWrites(bool),
    /// `timers on|off`.
    Timers(bool),
}

struct Args<'a> {
    cmd: &'a Command,
    words: &'a [Word],
}

fn err(cmd: &Command, at: Span, message: String, help: &str) -> Diagnostic {
    let d = Diagnostic::error("lang::bad-command", at, message).with_label("here");
    let d = if help.is_empty() {
        d
    } else {
        d.with_help(help)
    };
    let _ = cmd;
    d
}

impl<'a> Args<'a> {
    fn end(&self) -> Span {
        Span::new(self.cmd.span.end, self.cmd.span.end)
    }

    fn none_left(&self, usage: &str) -> Result<(), Diagnostic> {
        match self.words.first() {
            None => Ok(()),
            Some(w) => Err(err(
                self.cmd,
                w.span,
                format!("unexpected `{}` after `{}`", w.text, self.cmd.name),
                usage,
            )),
        }
    }

    fn next(&mut self, what: &str, usage: &str) -> Result<&'a Word, Diagnostic> {
        match self.words.split_first() {
            Some((w, rest)) => {
                self.words = rest;
                Ok(w)
            }
            None => Err(err(
                self.cmd,
                self.end(),
                format!("`{}` needs {what}", self.cmd.name),
                usage,
            )),
        }
    }

    fn number<T: std::str::FromStr>(&mut self, what: &str, usage: &str) -> Result<T, Diagnostic> {
        let w = self.next(what, usage)?;
        w.text.parse::<T>().map_err(|_| {
            err(
                self.cmd,
                w.span,
                format!("expected {what}, found `{}`", w.text),
                usage,
            )
        })
    }
}

fn on_off(w: &Word) -> Option<bool> {
    match w.text.as_str() {
        "on" | "--on" | "-e" | "--enable" | "enable" | "true" | "1" => Some(true),
        "off" | "--off" | "-d" | "--disable" | "disable" | "false" | "0" => Some(false),
        _ => None,
    }
}

fn phase(s: &str) -> Option<Phase> {
    Some(match s {
        "input" | "-i" | "--input" => Phase::Input,
        "proposal" | "propose" | "-p" | "--proposal" => Phase::Proposal,
        "decision" | "decide" | "-d" | "--decision" => Phase::Decision,
        "apply" | "-a" | "--apply" => Phase::Apply,
        "output" | "-o" | "--output" => Phase::Output,
        _ => return None,
    })
}

fn next_phase(p: Phase) -> Phase {
    match p {
        Phase::Input => Phase::Proposal,
        Phase::Proposal => Phase::Decision,
        Phase::Decision => Phase::Apply,
        Phase::Apply => Phase::Output,
        Phase::Output => Phase::Input,
    }
}

/// Command names that [`Directive::from_command`] understands (besides `source`, `pushd`, `popd`).
pub const COMMANDS: &[&str] = &[
    "multi-attributes",
    "srand",
    "indifferent-selection",
    "decide",
    "max-elaborations",
    "soar",
    "set-stop-phase",
    "watch",
    "trace",
    "learn",
    "chunk",
    "echo",
    "excise",
    "output",
    "warnings",
    "timers",
];

impl Directive {
    /// The directive a command asks for, or an error naming what is wrong (an unsupported
    /// command, a missing or malformed argument).
    pub fn from_command(cmd: &Command) -> Result<Directive, Diagnostic> {
        let mut a = Args {
            cmd,
            words: &cmd.args,
        };
        let d = match cmd.name.as_str() {
            "multi-attributes" => {
                const U: &str = "write `multi-attributes <attribute> [<count>]`";
                let attr = a.next("an attribute", U)?.text.clone();
                let n = if a.words.is_empty() {
                    10
                } else {
                    a.number::<u32>("a count", U)?
                };
                a.none_left(U)?;
                Directive::MultiAttributes { attr, n }
            }
            "srand" => {
                const U: &str = "write `srand <seed>` with a non-negative integer seed";
                let seed = a.number::<u64>("a seed", U)?;
                a.none_left(U)?;
                Directive::Srand(seed)
            }
            "indifferent-selection" => indifferent_selection(&mut a)?,
            "decide" => {
                const U: &str = "write `decide indifferent-selection --first` (or another policy)";
                let sub = a.next("a sub-command", U)?;
                match sub.text.as_str() {
                    "indifferent-selection" => indifferent_selection(&mut a)?,
                    "numeric-indifferent-mode" => {
                        const N: &str = "write `decide numeric-indifferent-mode --sum` or `--avg`";
                        let m = a.next("`--sum` or `--avg`", N)?;
                        let mode = match m.text.as_str() {
                            "--sum" | "-s" | "sum" => NumericIndifferentMode::Sum,
                            "--avg" | "-a" | "avg" => NumericIndifferentMode::Avg,
                            t => {
                                return Err(err(
                                    cmd,
                                    m.span,
                                    format!("expected `--sum` or `--avg`, found `{t}`"),
                                    N,
                                ));
                            }
                        };
                        a.none_left(N)?;
                        Directive::IndifferentSelection(IndifferentSelection {
                            numeric_indifferent_mode: Some(mode),
                            ..Default::default()
                        })
                    }
                    "set-random-seed" | "srand" => {
                        const S: &str = "write `decide set-random-seed <seed>`";
                        let seed = a.number::<u64>("a seed", S)?;
                        a.none_left(S)?;
                        Directive::Srand(seed)
                    }
                    other => return Err(unsupported(cmd, sub.span, &format!("decide {other}"))),
                }
            }
            "max-elaborations" => {
                const U: &str = "write `max-elaborations <n>`";
                let n = a.number::<u32>("a number", U)?;
                a.none_left(U)?;
                Directive::MaxElaborations(n)
            }
            "soar" => soar_setting(&mut a)?,
            "set-stop-phase" => {
                const U: &str =
                    "write `set-stop-phase [--before|--after] --apply` (or another phase)";
                let mut after = false;
                let mut p = None;
                while let Some((w, rest)) = a.words.split_first() {
                    a.words = rest;
                    match w.text.as_str() {
                        "-B" | "--before" => after = false,
                        "-A" | "--after" => after = true,
                        t => match phase(t) {
                            Some(ph) => p = Some(ph),
                            None => {
                                return Err(err(cmd, w.span, format!("unknown phase `{t}`"), U));
                            }
                        },
                    }
                }
                let Some(p) = p else {
                    return Err(err(
                        cmd,
                        a.end(),
                        "`set-stop-phase` needs a phase".into(),
                        U,
                    ));
                };
                Directive::StopPhase(if after { next_phase(p) } else { p })
            }
            "watch" | "trace" => {
                const U: &str = "write `watch <level>` with a level from 0 (none) to 5";
                let mut w = a.next("a level", U)?;
                if matches!(w.text.as_str(), "-l" | "--level") {
                    w = a.next("a level", U)?;
                }
                let level = match w.text.as_str() {
                    "none" => 0,
                    "decisions" => 1,
                    "phases" => 2,
                    "productions" => 3,
                    "wmes" => 4,
                    "preferences" => 5,
                    t => t.parse::<u8>().ok().filter(|l| *l <= 5).ok_or_else(|| {
                        err(
                            cmd,
                            w.span,
                            format!("expected a level from 0 to 5, found `{t}`"),
                            U,
                        )
                    })?,
                };
                a.none_left(U)?;
                Directive::Watch(level)
            }
            "learn" => {
                const U: &str = "write `learn --off` or `learn --on`";
                let w = a.next("`--on` or `--off`", U)?;
                let on = on_off(w).ok_or_else(|| {
                    err(
                        cmd,
                        w.span,
                        format!("expected `--on` or `--off`, found `{}`", w.text),
                        U,
                    )
                })?;
                a.none_left(U)?;
                Directive::Learn(on)
            }
            "chunk" => {
                const U: &str = "write `chunk never` (or always, only, except)";
                let w = a.next("a mode", U)?;
                let mode = match w.text.as_str() {
                    "always" => ChunkMode::Always,
                    "never" => ChunkMode::Never,
                    "only" => ChunkMode::Only,
                    "except" => ChunkMode::Except,
                    _ => match on_off(w) {
                        Some(true) => ChunkMode::Always,
                        Some(false) => ChunkMode::Never,
                        None => {
                            return Err(err(
                                cmd,
                                w.span,
                                format!("unknown chunking mode `{}`", w.text),
                                U,
                            ));
                        }
                    },
                };
                a.none_left(U)?;
                Directive::Chunk(mode)
            }
            "echo" => Directive::Echo(
                cmd.args
                    .iter()
                    .map(|w| w.text.as_str())
                    .collect::<Vec<_>>()
                    .join(" "),
            ),
            "excise" => excise(&mut a)?,
            "output" => {
                const U: &str = "write `output warnings off` or `output agent-writes off`";
                let what = a.next("a setting", U)?;
                let w = a.next("`on` or `off`", U)?;
                let on = on_off(w).ok_or_else(|| {
                    err(
                        cmd,
                        w.span,
                        format!("expected `on` or `off`, found `{}`", w.text),
                        U,
                    )
                })?;
                a.none_left(U)?;
                match what.text.as_str() {
                    "warnings" => Directive::OutputWarnings(on),
                    "agent-writes" => Directive::OutputAgentWrites(on),
                    other => return Err(unsupported(cmd, what.span, &format!("output {other}"))),
                }
            }
            "warnings" | "timers" => {
                let u = format!("write `{} on` or `{} off`", cmd.name, cmd.name);
                let w = a.next("`on` or `off`", &u)?;
                let on = on_off(w).ok_or_else(|| {
                    err(
                        cmd,
                        w.span,
                        format!("expected `on` or `off`, found `{}`", w.text),
                        &u,
                    )
                })?;
                a.none_left(&u)?;
                if cmd.name == "timers" {
                    Directive::Timers(on)
                } else {
                    Directive::OutputWarnings(on)
                }
            }
            other => {
                let name_span = Span::new(cmd.span.start, cmd.span.start + other.len());
                return Err(unsupported(cmd, name_span, other));
            }
        };
        Ok(d)
    }
}

/// The error for a command (or sub-command) the engine does not carry out.
pub fn unsupported(cmd: &Command, at: Span, what: &str) -> Diagnostic {
    let _ = cmd;
    Diagnostic::error(
        "lang::unsupported-command",
        at,
        format!("`{what}` is not a command this engine supports"),
    )
    .with_label("unsupported command")
    .with_help(format!(
        "supported: sp, gp, source, pushd, popd, {}; remove the command, or load with `--lenient` to skip it with a warning",
        COMMANDS.join(", ")
    ))
}

fn indifferent_selection(a: &mut Args<'_>) -> Result<Directive, Diagnostic> {
    const U: &str = "policies: --first --last --softmax --epsilon-greedy --boltzmann --random; parameters: --epsilon N --temperature N --numeric-indifferent-mode sum|avg";
    let mut s = IndifferentSelection::default();
    while let Some((w, rest)) = a.words.split_first() {
        a.words = rest;
        let policy = match w.text.as_str() {
            "-f" | "--first" => Some(ExplorationPolicy::First),
            "-l" | "--last" => Some(ExplorationPolicy::Last),
            "-s" | "--softmax" => Some(ExplorationPolicy::Softmax),
            "-g" | "--epsilon-greedy" => Some(ExplorationPolicy::EpsilonGreedy),
            "-b" | "--boltzmann" => Some(ExplorationPolicy::Boltzmann),
            "-x" | "--random" | "--random-uniform" | "random-uniform" => {
                Some(ExplorationPolicy::Random)
            }
            _ => None,
        };
        if let Some(p) = policy {
            s.policy = Some(p);
            continue;
        }
        match w.text.as_str() {
            "-e" | "--epsilon" => {
                let v = a.number::<f64>("a number for --epsilon", U)?;
                if !(0.0..=1.0).contains(&v) {
                    return Err(err(
                        a.cmd,
                        w.span,
                        format!("--epsilon must be between 0 and 1, found {v}"),
                        U,
                    ));
                }
                s.epsilon = Some(v);
            }
            "-t" | "--temperature" => {
                let v = a.number::<f64>("a number for --temperature", U)?;
                if v.is_nan() || v <= 0.0 {
                    return Err(err(
                        a.cmd,
                        w.span,
                        format!("--temperature must be positive, found {v}"),
                        U,
                    ));
                }
                s.temperature = Some(v);
            }
            "--numeric-indifferent-mode" | "-n" => {
                let m = a.next("`sum` or `avg`", U)?;
                s.numeric_indifferent_mode = Some(match m.text.as_str() {
                    "sum" | "--sum" => NumericIndifferentMode::Sum,
                    "avg" | "--avg" => NumericIndifferentMode::Avg,
                    t => {
                        return Err(err(
                            a.cmd,
                            m.span,
                            format!("expected `sum` or `avg`, found `{t}`"),
                            U,
                        ));
                    }
                });
            }
            t => {
                return Err(err(
                    a.cmd,
                    w.span,
                    format!("unknown indifferent-selection option `{t}`"),
                    U,
                ));
            }
        }
    }
    Ok(Directive::IndifferentSelection(s))
}

fn soar_setting(a: &mut Args<'_>) -> Result<Directive, Diagnostic> {
    const U: &str =
        "supported: `soar max-elaborations N`, `soar max-goal-depth N`, `soar stop-phase <phase>`";
    let what = a.next("a setting", U)?;
    let d = match what.text.as_str() {
        "max-elaborations" => Directive::MaxElaborations(a.number("a number", U)?),
        "max-goal-depth" => Directive::MaxGoalDepth(a.number("a number", U)?),
        "stop-phase" => {
            let w = a.next("a phase (input, proposal, decision, apply, output)", U)?;
            Directive::StopPhase(phase(&w.text).ok_or_else(|| {
                err(
                    a.cmd,
                    w.span,
                    format!("unknown phase `{}`", w.text),
                    "phases: input, proposal, decision, apply, output",
                )
            })?)
        }
        other => return Err(unsupported(a.cmd, what.span, &format!("soar {other}"))),
    };
    a.none_left(U)?;
    Ok(d)
}

fn excise(a: &mut Args<'_>) -> Result<Directive, Diagnostic> {
    const U: &str = "write `excise <production>...` or `excise --all`";
    let first = a.next("a production name or `--all`", U)?;
    let target = match first.text.as_str() {
        "-a" | "--all" => ExciseTarget::All,
        "-c" | "--chunks" => ExciseTarget::Chunks,
        "-d" | "--default" => ExciseTarget::Default,
        "-u" | "--user" => ExciseTarget::User,
        "-t" | "--task" => ExciseTarget::Task,
        t if t.starts_with('-') => {
            return Err(err(
                a.cmd,
                first.span,
                format!("unknown excise option `{t}`"),
                U,
            ));
        }
        _ => {
            let mut names = vec![first.text.clone()];
            names.extend(a.words.iter().map(|w| w.text.clone()));
            a.words = &[];
            ExciseTarget::Names(names)
        }
    };
    a.none_left(U)?;
    Ok(Directive::Excise(target))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lang::{ast::Item, parse_str};

    fn directive(text: &str) -> Result<Directive, Diagnostic> {
        let (items, _) = parse_str(text);
        match &items[0] {
            Item::Command(c) => Directive::from_command(c),
            Item::Production(_) => panic!("not a command"),
        }
    }

    #[test]
    fn the_commands_agents_use() {
        assert_eq!(
            directive("multi-attributes disk 7").unwrap(),
            Directive::MultiAttributes {
                attr: "disk".into(),
                n: 7
            }
        );
        assert_eq!(directive("srand 3").unwrap(), Directive::Srand(3));
        assert_eq!(directive("watch 0").unwrap(), Directive::Watch(0));
        assert_eq!(directive("learn -d").unwrap(), Directive::Learn(false));
        assert_eq!(directive("learn --off").unwrap(), Directive::Learn(false));
        assert_eq!(
            directive("chunk --off").unwrap(),
            Directive::Chunk(ChunkMode::Never)
        );
        assert_eq!(
            directive("chunk always").unwrap(),
            Directive::Chunk(ChunkMode::Always)
        );
        assert_eq!(
            directive("soar max-goal-depth 100").unwrap(),
            Directive::MaxGoalDepth(100)
        );
        assert_eq!(
            directive("soar stop-phase apply").unwrap(),
            Directive::StopPhase(Phase::Apply)
        );
        assert_eq!(
            directive("set-stop-phase --after --decision").unwrap(),
            Directive::StopPhase(Phase::Apply)
        );
        assert_eq!(
            directive("max-elaborations 50000").unwrap(),
            Directive::MaxElaborations(50000)
        );
        assert_eq!(
            directive("output agent-writes off").unwrap(),
            Directive::OutputAgentWrites(false)
        );
        assert_eq!(
            directive("echo hello  world").unwrap(),
            Directive::Echo("hello world".into())
        );
        assert_eq!(
            directive("decide indifferent-selection --epsilon-greedy --epsilon 0").unwrap(),
            Directive::IndifferentSelection(IndifferentSelection {
                policy: Some(ExplorationPolicy::EpsilonGreedy),
                epsilon: Some(0.0),
                ..Default::default()
            })
        );
        assert_eq!(
            directive("excise a b").unwrap(),
            Directive::Excise(ExciseTarget::Names(vec!["a".into(), "b".into()]))
        );
    }

    #[test]
    fn bad_and_unknown_commands_are_errors() {
        assert_eq!(
            directive("rete-net -l x.soarx").unwrap_err().code,
            "lang::unsupported-command"
        );
        assert_eq!(directive("srand x").unwrap_err().code, "lang::bad-command");
        assert_eq!(directive("watch 9").unwrap_err().code, "lang::bad-command");
        assert_eq!(
            directive("multi-attributes").unwrap_err().code,
            "lang::bad-command"
        );
        assert_eq!(
            directive("soar wait-snc on").unwrap_err().code,
            "lang::unsupported-command"
        );
        assert_eq!(
            directive("indifferent-selection --epsilon 2")
                .unwrap_err()
                .code,
            "lang::bad-command"
        );
    }
}
