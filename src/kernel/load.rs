//! Applying a rule file's items to an agent: productions are added, commands change
//! settings (`srand`, `indifferent-selection`, `max-elaborations`, `watch`, ...).
//!
//! Commands that only matter to Soar features out of scope (learning, timers, warnings)
//! are accepted and have no effect; any other command is an error naming it, so nothing a
//! user wrote is silently ignored.

use super::agent::{Agent, Phase};
use super::exploration::{NumericMode, Policy};
use crate::lang::ast::{Command, Item};

/// What went wrong applying one item.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{message}")]
pub struct LoadError {
    /// What was wrong, naming the production or command.
    pub message: String,
    /// Byte span of the item.
    pub span: crate::lang::ast::Span,
}

/// What applying the items did.
#[derive(Debug, Default, Clone, PartialEq)]
pub struct LoadSummary {
    /// Productions added.
    pub productions: usize,
    /// Commands applied.
    pub commands: usize,
    /// Text `echo` printed.
    pub echoed: Vec<String>,
}

impl Agent {
    /// Apply items in order. Every bad item is reported; the good ones are applied.
    pub fn load_items(&mut self, items: &[Item]) -> (LoadSummary, Vec<LoadError>) {
        let mut sum = LoadSummary::default();
        let mut errs = Vec::new();
        for it in items {
            match it {
                Item::Production(p) => match self.add_production(p) {
                    Ok(()) => sum.productions += 1,
                    Err(e) => errs.push(LoadError { message: e.to_string(), span: p.span }),
                },
                Item::Command(c) => match self.apply_command(c) {
                    Ok(echo) => {
                        sum.commands += 1;
                        sum.echoed.extend(echo);
                    }
                    Err(m) => errs.push(LoadError { message: m, span: c.span }),
                },
            }
        }
        (sum, errs)
    }

    /// Apply one command; returns text to echo.
    pub fn apply_command(&mut self, c: &Command) -> Result<Option<String>, String> {
        let args: Vec<&str> = c.args.iter().map(|w| w.text.as_str()).collect();
        let number = |s: Option<&&str>, what: &str| -> Result<f64, String> {
            s.and_then(|x| x.parse::<f64>().ok()).ok_or_else(|| format!("`{}` needs a number for {what}", c.name))
        };
        match c.name.as_str() {
            "multi-attributes" | "learn" | "chunk" | "timers" | "warnings" | "output" | "verbose"
            | "gds-print" | "init-soar" | "save-backtraces" | "set-default-depth" => Ok(None),
            "source" | "pushd" | "popd" | "cd" => {
                Err(format!("`{}` must be resolved by the loader (lang::load)", c.name))
            }
            "echo" => Ok(Some(args.join(" "))),
            "srand" => {
                let seed = number(args.first(), "the seed")?;
                self.srand(seed as u64);
                Ok(None)
            }
            "watch" | "trace" => {
                if let Some(l) = args.first().and_then(|a| a.parse::<u8>().ok()) {
                    self.tracer.watch = l.min(5);
                }
                Ok(None)
            }
            "max-elaborations" => {
                self.settings.max_elaborations = number(args.first(), "the limit")? as u32;
                Ok(None)
            }
            "max-goal-depth" => {
                self.settings.max_goal_depth = number(args.first(), "the limit")? as u32;
                Ok(None)
            }
            "set-stop-phase" | "stop-phase" => self.stop_phase(args.first().copied()).map(|_| None),
            "soar" => match args.first().copied() {
                Some("max-elaborations") => {
                    self.settings.max_elaborations = number(args.get(1), "the limit")? as u32;
                    Ok(None)
                }
                Some("max-goal-depth") => {
                    self.settings.max_goal_depth = number(args.get(1), "the limit")? as u32;
                    Ok(None)
                }
                Some("stop-phase") => self.stop_phase(args.get(1).copied()).map(|_| None),
                Some("timers") | Some("wait-snc") | None => Ok(None),
                Some(other) => Err(format!("`soar {other}` is not supported")),
            },
            "decide" if args.first() == Some(&"indifferent-selection") => {
                self.indifferent_selection(&args[1..]).map(|_| None)
            }
            "indifferent-selection" => self.indifferent_selection(&args).map(|_| None),
            "excise" => {
                for a in &args {
                    if *a == "--all" || *a == "-a" {
                        let names: Vec<String> = self.productions().map(|p| p.name.clone()).collect();
                        for n in names {
                            self.excise(&n);
                        }
                    } else if !a.starts_with('-') && !self.excise(a) {
                        return Err(format!("`excise`: no production named {a}"));
                    }
                }
                Ok(None)
            }
            other => Err(format!("unsupported command `{other}`")),
        }
    }

    fn stop_phase(&mut self, p: Option<&str>) -> Result<(), String> {
        self.settings.stop_phase = match p.map(|s| s.trim_start_matches('-')) {
            Some("input") => Phase::Input,
            Some("proposal") | Some("propose") => Phase::Propose,
            Some("decision") | Some("decide") => Phase::Decide,
            Some("apply") => Phase::Apply,
            Some("output") => Phase::Output,
            other => return Err(format!("unknown stop phase {other:?}: expected input, proposal, decision, apply or output")),
        };
        Ok(())
    }

    fn indifferent_selection(&mut self, args: &[&str]) -> Result<(), String> {
        let ex = &mut self.settings.exploration;
        let mut i = 0;
        while i < args.len() {
            let a = args[i];
            let value = |j: usize| -> Result<f64, String> {
                args.get(j).and_then(|x| x.parse::<f64>().ok()).ok_or_else(|| format!("`indifferent-selection {a}` needs a number"))
            };
            match a {
                "--first" | "-f" => ex.policy = Policy::First,
                "--last" | "-l" => ex.policy = Policy::Last,
                "--softmax" | "-s" => ex.policy = Policy::Softmax,
                "--epsilon-greedy" | "-g" => ex.policy = Policy::EpsilonGreedy,
                "--boltzmann" | "-b" => ex.policy = Policy::Boltzmann,
                "--random" | "--random-uniform" | "-x" => ex.policy = Policy::RandomUniform,
                "--epsilon" | "-e" => {
                    ex.epsilon = value(i + 1)?;
                    i += 1;
                }
                "--temperature" | "-t" => {
                    ex.temperature = value(i + 1)?;
                    i += 1;
                }
                "--numeric-indifferent-mode" => {
                    ex.mode = match args.get(i + 1).copied() {
                        Some("--sum") | Some("sum") => NumericMode::Sum,
                        Some("--avg") | Some("avg") => NumericMode::Avg,
                        other => return Err(format!("unknown numeric-indifferent mode {other:?}")),
                    };
                    i += 1;
                }
                "--sum" => ex.mode = NumericMode::Sum,
                "--avg" => ex.mode = NumericMode::Avg,
                other => return Err(format!("unknown indifferent-selection option {other}")),
            }
            i += 1;
        }
        Ok(())
    }
}
