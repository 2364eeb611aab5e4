//! Applying loaded rule files to an agent: productions are added in load order and
//! directives (`srand`, `indifferent-selection`, `max-elaborations`, `watch`, `excise`...)
//! change the agent's settings at the point where they stand in the files.
//!
//! Directives for features out of scope (learning, timers, warnings) are accepted and
//! have no effect — `lang` already refused anything it does not know.

use super::agent::{Agent, Phase};
use super::exploration::{NumericMode, Policy};
use super::production::Production;
use crate::lang::directive::{Directive, ExciseTarget, ExplorationPolicy, NumericIndifferentMode};
use crate::lang::load::{Loaded, LoadedItem};
use crate::lang::{Diagnostic, ast};

/// What loading did.
#[derive(Debug, Default, Clone)]
pub struct LoadSummary {
    /// Productions added.
    pub productions: usize,
    /// Directives applied.
    pub directives: usize,
    /// Text that `echo` printed.
    pub echoed: Vec<String>,
    /// Productions not added because each duplicates one already loaded (Soar's
    /// "Ignoring B because it is a duplicate of A"), as warnings at their names.
    pub ignored: Vec<Diagnostic>,
}

impl Agent {
    /// Add every production and apply every directive of `loaded`, in order. Problems
    /// come back as diagnostics and the rest loads: a production that fails Soar's
    /// pre-load checks ([`crate::lang::check::check_production`]: a condition not linked
    /// to a state, an unbound RHS variable, ...) is refused with the checks' errors, since
    /// the kernel relies on what they guarantee, and so is one the matcher cannot compile.
    /// (Callers that print the checks' warnings run [`crate::lang::check::check`] first.)
    /// A production that duplicates one already loaded is not added, as in Soar; the
    /// summary's `ignored` says so.
    pub fn load(&mut self, loaded: &Loaded) -> (LoadSummary, Vec<Diagnostic>) {
        let mut sum = LoadSummary::default();
        let mut diags = Vec::new();
        // Every production is compiled first, and what they all do with attributes noted,
        // so that the join order of each is planned knowing the productions after it (an
        // apply rule that replaces a counter comes after the proposal that tests it).
        // A production refused comes with its errors.
        let compiled: Vec<Option<Result<Production, Vec<Diagnostic>>>> = loaded
            .items
            .iter()
            .map(|item| match item {
                LoadedItem::Production { production, file } => {
                    let failed: Vec<Diagnostic> =
                        crate::lang::check::check_production(production, *file)
                            .into_iter()
                            .filter(Diagnostic::is_error)
                            .collect();
                    if !failed.is_empty() {
                        return Some(Err(failed));
                    }
                    Some(
                        Production::compile(production, &mut self.syms).map_err(|e| {
                            vec![
                                Diagnostic::error("kernel", production.span, e.to_string())
                                    .in_file(*file),
                            ]
                        }),
                    )
                }
                LoadedItem::Directive { .. } => None,
            })
            .collect();
        for p in compiled.iter().flatten().flatten() {
            self.valued.note(p, &self.syms);
        }
        for (item, prod) in loaded.items.iter().zip(compiled) {
            match (item, prod) {
                (LoadedItem::Production { production, file }, Some(prod)) => match prod {
                    Ok(p) => match self.add_compiled(p) {
                        None => sum.productions += 1,
                        Some(other) => sum.ignored.push(ignored(production, *file, &other)),
                    },
                    Err(failed) => diags.extend(failed),
                },
                (LoadedItem::Production { .. }, None) => {}
                (
                    LoadedItem::Directive {
                        directive,
                        file,
                        span,
                    },
                    _,
                ) => {
                    sum.directives += 1;
                    if let Err(m) = self.apply_directive(directive, &mut sum.echoed) {
                        diags.push(Diagnostic::error("kernel", *span, m).in_file(*file));
                    }
                }
            }
        }
        (sum, diags)
    }

    /// Load productions from text with no `source` (for tests and examples); panics never,
    /// returns the diagnostics of parsing and loading.
    pub fn load_text(&mut self, text: &str) -> Vec<Diagnostic> {
        let loaded = crate::lang::load::load_str("<text>", text, &Default::default());
        let mut diags = loaded.diagnostics.clone();
        if !loaded.has_errors() {
            diags.extend(self.load(&loaded).1);
        }
        diags
    }

    /// Apply commands given before an agent is loaded (`srand 3`, `chunk never`), as the
    /// conformance runner and the benchmarks do; the first one that does not apply is an
    /// error naming it and what was wrong.
    pub fn apply_pre_commands<S: AsRef<str>>(&mut self, pre: &[S]) -> Result<(), String> {
        for p in pre {
            let p = p.as_ref();
            let diags = self.load_text(p);
            if let Some(d) = diags.iter().find(|d| d.is_error()) {
                return Err(format!("bad pre-command `{p}`: {}", d.message));
            }
        }
        Ok(())
    }

    /// Apply one directive.
    pub fn apply_directive(
        &mut self,
        d: &Directive,
        echoed: &mut Vec<String>,
    ) -> Result<(), String> {
        match d {
            Directive::MultiAttributes { attr, n } => {
                // A join-order hint: attribute `attr` has about `n` values per identifier.
                let a = self.syms.str(attr);
                self.matcher.set_multi_attribute(a, *n);
            }
            Directive::Learn(_)
            | Directive::Chunk(_)
            | Directive::OutputWarnings(_)
            | Directive::OutputAgentWrites(_)
            | Directive::Timers(_) => {}
            Directive::Srand(s) => self.srand(*s),
            Directive::IndifferentSelection(sel) => {
                let ex = &mut self.settings.exploration;
                if let Some(p) = sel.policy {
                    ex.policy = match p {
                        ExplorationPolicy::First => Policy::First,
                        ExplorationPolicy::Last => Policy::Last,
                        ExplorationPolicy::Softmax => Policy::Softmax,
                        ExplorationPolicy::EpsilonGreedy => Policy::EpsilonGreedy,
                        ExplorationPolicy::Boltzmann => Policy::Boltzmann,
                        ExplorationPolicy::Random => Policy::RandomUniform,
                    };
                }
                if let Some(e) = sel.epsilon {
                    ex.epsilon = e;
                }
                if let Some(t) = sel.temperature {
                    ex.temperature = t;
                }
                if let Some(m) = sel.numeric_indifferent_mode {
                    ex.mode = match m {
                        NumericIndifferentMode::Sum => NumericMode::Sum,
                        NumericIndifferentMode::Avg => NumericMode::Avg,
                    };
                }
            }
            Directive::MaxElaborations(n) => self.settings.max_elaborations = *n,
            Directive::MaxGoalDepth(n) => self.settings.max_goal_depth = *n,
            Directive::StopPhase(p) => {
                self.settings.stop_phase = match p {
                    crate::lang::directive::Phase::Input => Phase::Input,
                    crate::lang::directive::Phase::Proposal => Phase::Propose,
                    crate::lang::directive::Phase::Decision => Phase::Decide,
                    crate::lang::directive::Phase::Apply => Phase::Apply,
                    crate::lang::directive::Phase::Output => Phase::Output,
                }
            }
            Directive::Watch(l) => self.tracer.watch = (*l).min(5),
            Directive::Echo(t) => echoed.push(t.clone()),
            Directive::Excise(t) => match t {
                ExciseTarget::Names(names) => {
                    for n in names {
                        if !self.excise(n) {
                            return Err(format!("excise: no production named {n}"));
                        }
                    }
                }
                _ => {
                    let default = |p: &ast::Production| p.flags.contains(&ast::Flag::Default);
                    let names: Vec<String> = self
                        .productions()
                        .filter(|p| match t {
                            ExciseTarget::Default => default(&p.ast),
                            ExciseTarget::User | ExciseTarget::Task => !default(&p.ast),
                            ExciseTarget::Chunks => false,
                            _ => true,
                        })
                        .map(|p| p.name.clone())
                        .collect();
                    for n in names {
                        self.excise(&n);
                    }
                }
            },
        }
        Ok(())
    }
}

/// The warning for production `p`, not added because it duplicates `other`.
fn ignored(p: &ast::Production, file: crate::lang::FileId, other: &str) -> Diagnostic {
    Diagnostic::warning(
        "kernel::duplicate-production",
        p.name_span,
        format!("Ignoring {} because it is a duplicate of {other}", p.name),
    )
    .in_file(file)
    .with_label("the same conditions and actions")
    .with_help(format!(
        "Soar does not add a production whose conditions (in any order, with any variable \
         names) and actions are those of one already loaded, so `{}` never fires; remove it, \
         or change it if it is meant to do something else",
        p.name
    ))
}
