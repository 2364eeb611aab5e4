//! Trace events and their writers: Soar-style text at watch levels 0–5, and JSON Lines.
//!
//! # Brief overview
//! The kernel emits typed [`Event`]s into a [`Tracer`]; one event stream feeds the text
//! trace, the JSON trace and the statistics. Events are only built when a sink wants them
//! (see [`Tracer::wants`]), so a silent run pays nothing. The text form follows Soar 9.6's
//! own (`     1:    O: O1 (initialize)`, substates indented three spaces per level); the
//! JSON form is one object per line with a `"event"` tag, documented in ARCHITECTURE.md.

use serde::Serialize;
use std::io::Write;

/// One candidate of a decision, for "why was this operator chosen".
#[derive(Clone, Debug, Serialize)]
pub struct Candidate {
    /// The operator (`O3`).
    pub id: String,
    /// Its `^name`, if it has one.
    pub name: Option<String>,
    /// The preferences for it, as Soar prints them (`+`, `=`, `> O4`, `= 0.7`).
    pub preferences: Vec<String>,
    /// Summed (or averaged) numeric-indifferent value, if any.
    pub numeric: Option<f64>,
}

/// Something that happened in the kernel.
#[derive(Clone, Debug, Serialize)]
#[serde(tag = "event", rename_all = "kebab-case")]
pub enum Event {
    /// A phase began, or ended.
    Phase {
        /// `input`, `propose`, `decide`, `apply`, `output`.
        phase: &'static str,
        /// Decision cycle number (from 1).
        decision: u64,
        /// True at the phase's end.
        end: bool,
    },
    /// An elaboration cycle of the apply phase fires its productions (`firing`) or makes
    /// its working-memory changes: Soar's "Firing Productions (PE) For State At Depth 2"
    /// and "Change Working Memory (PE)".
    ApplyCycle {
        /// The productions' firing (false: the working-memory changes).
        firing: bool,
        /// o-supported firings only (Soar's PE cycle; else IE).
        pe: bool,
        /// The highest active goal level.
        level: u32,
    },
    /// The waterfall fires at a goal within one elaboration cycle (Soar's "Inner
    /// Elaboration Phase, active level 1 goal S1").
    InnerElaboration {
        /// The goal's level.
        level: u32,
        /// The goal (`S1`).
        goal: String,
    },
    /// An operator or states removed because what chose them changed (Soar's consistency
    /// messages: "REMOVING: Operator from context slot (proposal no longer matches): ...",
    /// "Removing state S2 because of an operator removal.").
    Consistency {
        /// Soar's message.
        message: String,
    },
    /// A match below the highest active goal not fired because it would change something
    /// at or above the change level (Soar's "*** Waterfall: aborting firing because ...").
    Waterfall {
        /// Soar's message.
        message: String,
    },
    /// An operator was selected.
    Operator {
        /// Decision number.
        decision: u64,
        /// Goal depth of the state (1 = top).
        level: u32,
        /// The operator identifier.
        id: String,
        /// Its name.
        name: Option<String>,
        /// The candidates the decision chose among.
        candidates: Vec<Candidate>,
        /// How it was chosen: `unique`, `require`, `best`, or the exploration policy.
        chosen_by: String,
    },
    /// A substate was created for an impasse.
    Substate {
        /// Decision number.
        decision: u64,
        /// Goal depth of the new state's superstate.
        level: u32,
        /// The new state (`S2`).
        id: String,
        /// `tie`, `conflict`, `constraint-failure`, `operator no-change`, `state no-change`.
        impasse: String,
        /// The items the impasse is over.
        items: Vec<String>,
    },
    /// A production fired or retracted.
    Firing {
        /// The production.
        production: String,
        /// True for a retraction.
        retract: bool,
        /// Goal depth it matched at.
        level: u32,
        /// o-supported.
        o_support: bool,
    },
    /// A WME entered or left working memory.
    Wme {
        /// True for an addition.
        add: bool,
        /// Timetag.
        timetag: u64,
        /// `(S1 ^attr value)` as text.
        text: String,
    },
    /// A preference entered or left preference memory.
    Preference {
        /// True for an addition.
        add: bool,
        /// The preference itself: `(S1 ^operator O1 +)`, `(S1 ^operator O1 > O2)`.
        text: String,
        /// Whether it is o-supported.
        o_supported: bool,
        /// The goal level it was made at (1 is the top state).
        level: u32,
        /// What made it: a production, or a justification (`justify5`).
        production: String,
        /// Not entered: an o-supported acceptable preference at the top state for a value
        /// one already gives (Soar: "ALREADY SUPPORTED ON TOP LEVEL.  IGNORING.").
        ignored: bool,
    },
    /// Text from `(write)`.
    Output {
        /// The text.
        text: String,
    },
    /// A warning (bad RHS call, max elaborations, ...).
    Warning {
        /// The message.
        message: String,
    },
}

/// Where trace events go.
pub struct Tracer {
    /// Soar watch level for the text trace (0 = only `(write)` output and warnings).
    pub watch: u8,
    text: Option<Box<dyn Write>>,
    json: Option<Box<dyn Write>>,
    captured: Option<String>,
    /// Whether the text trace ends with a newline (Soar starts trace lines on a fresh line).
    fresh_line: bool,
    /// Decision events held back until the decision phase ends (see [`Tracer::hold_decisions`]).
    held: Option<Vec<Event>>,
    /// Which sinks are on ([`TEXT_SINK`], [`JSON_SINK`]): a silent run's `wants` is one
    /// test, and the kernel asks it at every phase, elaboration cycle and WME.
    sinks: u8,
}

/// A text sink (written or captured) is on.
const TEXT_SINK: u8 = 1;
/// The JSON sink is on.
const JSON_SINK: u8 = 2;

impl Default for Tracer {
    fn default() -> Self {
        Tracer {
            watch: 1,
            text: None,
            json: None,
            captured: None,
            fresh_line: true,
            held: None,
            sinks: 0,
        }
    }
}

impl Tracer {
    /// A tracer that writes nothing.
    pub fn silent() -> Tracer {
        Tracer {
            watch: 0,
            ..Default::default()
        }
    }

    /// Send the text trace to `w`.
    pub fn text_to(&mut self, w: Box<dyn Write>) {
        self.text = Some(w);
        self.sinks |= TEXT_SINK;
    }

    /// Send the JSON Lines trace to `w`.
    pub fn json_to(&mut self, w: Box<dyn Write>) {
        self.json = Some(w);
        self.sinks |= JSON_SINK;
    }

    /// Keep the text trace in memory (for tests and the library API); see [`Tracer::take_captured`].
    pub fn capture(&mut self) {
        self.captured = Some(String::new());
        self.sinks |= TEXT_SINK;
    }

    /// The captured text so far, emptying the buffer.
    pub fn take_captured(&mut self) -> String {
        self.captured
            .as_mut()
            .map(std::mem::take)
            .unwrap_or_default()
    }

    /// Whether an event needing watch level `level` would go anywhere.
    #[inline]
    pub fn wants(&self, level: u8) -> bool {
        self.sinks != 0 && (self.sinks & JSON_SINK != 0 || self.watch >= level)
    }

    /// Whether the JSON trace is on (only it shows a decision's candidates).
    pub fn wants_json(&self) -> bool {
        self.json.is_some()
    }

    /// Hold back operator selections and new substates until [`Tracer::release_decisions`].
    /// Soar prints a decision once the decision phase has made its working-memory changes
    /// (`print_lowest_slot_in_context_stack` after `do_decide_phase`), so at watch 4 the
    /// selected operator's WME comes before the `O: O1 (go)` line.
    pub fn hold_decisions(&mut self) {
        if self.sinks != 0 {
            self.held.get_or_insert_with(Vec::new);
        }
    }

    /// Record the decision events held back since [`Tracer::hold_decisions`], in order.
    pub fn release_decisions(&mut self) {
        if let Some(held) = self.held.take() {
            for e in &held {
                self.emit(e);
            }
        }
    }

    /// Record an event.
    pub fn emit(&mut self, e: &Event) {
        if let Some(held) = self.held.as_mut()
            && matches!(e, Event::Operator { .. } | Event::Substate { .. })
        {
            held.push(e.clone());
            return;
        }
        if let Some(j) = self.json.as_mut()
            && let Ok(line) = serde_json::to_string(e)
        {
            let _ = writeln!(j, "{line}");
        }
        if self.text.is_none() && self.captured.is_none() {
            return;
        }
        if let Some(mut t) = text_line(e, self.watch) {
            // Soar starts most trace lines on a line of their own; the apply phase's
            // subphase lines (tab first) and `write` output follow what came before.
            if !self.fresh_line && !matches!(e, Event::Output { .. } | Event::ApplyCycle { .. }) {
                t.insert(0, '\n');
            }
            if let Some(last) = t.chars().last() {
                self.fresh_line = last == '\n';
            }
            if let Some(c) = self.captured.as_mut() {
                c.push_str(&t);
            }
            if let Some(w) = self.text.as_mut() {
                let _ = w.write_all(t.as_bytes());
            }
        }
    }

    /// Flush the writers.
    pub fn flush(&mut self) {
        if let Some(w) = self.text.as_mut() {
            let _ = w.flush();
        }
        if let Some(w) = self.json.as_mut() {
            let _ = w.flush();
        }
    }
}

/// Soar's indentation for a decision line at goal depth `level`.
fn indent(level: u32) -> String {
    " ".repeat(1 + 3 * level as usize)
}

/// The text form of an event at a watch level, with its line end; `None` if the level hides it.
pub fn text_line(e: &Event, watch: u8) -> Option<String> {
    match e {
        Event::Output { text } => Some(text.clone()),
        Event::Warning { message } => Some(format!("Warning: {message}\n")),
        Event::Operator {
            decision,
            level,
            id,
            name,
            ..
        } if watch >= 1 => Some(format!(
            "{decision:>6}:{}O: {id}{}\n",
            indent(*level),
            name.as_ref().map(|n| format!(" ({n})")).unwrap_or_default()
        )),
        Event::Substate {
            decision,
            level,
            id,
            impasse,
            ..
        } if watch >= 1 => Some(format!(
            "{decision:>6}:{}==>S: {id} ({impasse})\n",
            indent(*level)
        )),
        Event::Phase { phase, end, .. } if watch >= 2 => {
            // Soar 9.6's `print_phase` texts (the input phase's have a trailing space).
            let (name, pad) = match *phase {
                "input" => ("Input", " "),
                "propose" => ("Propose", ""),
                "decide" => ("Decision", ""),
                "apply" => ("Application", ""),
                _ => ("Output", ""),
            };
            let end = if *end { "END " } else { "" };
            Some(format!("--- {end}{name} Phase ---{pad}\n"))
        }
        Event::ApplyCycle { firing, pe, level } if watch >= 2 => {
            let kind = if *pe { "PE" } else { "IE" };
            Some(if *firing {
                format!("\t--- Firing Productions ({kind}) For State At Depth {level} ---\n")
            } else {
                format!("\t--- Change Working Memory ({kind}) ---\n")
            })
        }
        Event::InnerElaboration { level, goal } if watch >= 3 => Some(format!(
            "--- Inner Elaboration Phase, active level {level} goal {goal} ---\n"
        )),
        Event::Consistency { message } if watch >= 2 => Some(format!("{message}\n")),
        Event::Waterfall { message } if watch >= 3 => Some(format!("{message}\n")),
        Event::Firing {
            production,
            retract,
            ..
        } if watch >= 3 => Some(format!(
            "{} {production}\n",
            if *retract { "Retracting" } else { "Firing" }
        )),
        Event::Wme { add, timetag, text } if watch >= 4 => Some(format!(
            "{}: ({timetag}: {})\n",
            if *add { "=>WM" } else { "<=WM" },
            &text[1..text.len() - 1]
        )),
        // Soar's `print_preference` between the sign and the maker: `  :O ` before the
        // closing parenthesis when o-supported, the level after it below the top state.
        Event::Preference {
            add,
            text,
            o_supported,
            level,
            production,
            ignored,
        } if watch >= 5 => {
            let inner = text.strip_suffix(')').unwrap_or(text);
            let o = if *o_supported { "  :O " } else { "" };
            let at = if *level > 1 {
                format!(" [level {level}]")
            } else {
                String::new()
            };
            let note = if *ignored {
                " ALREADY SUPPORTED ON TOP LEVEL.  IGNORING."
            } else {
                ""
            };
            Some(format!(
                "{} {inner}{o}){at} ({production}){note}\n",
                if *add { "+" } else { "-" }
            ))
        }
        _ => None,
    }
}
