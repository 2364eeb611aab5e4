//! A production as the kernel keeps it: the matcher's rule for the left-hand side and the
//! right-hand side lowered to actions over variable numbers.
//!
//! Right-hand-side dotted paths become chains of actions through new identifiers
//! (`(<s> ^a.b 1)` makes `(<s> ^a <#a>)` and `(<#a> ^b 1)`), each value's preferences
//! become one action each, and variables the left-hand side does not bind are numbered
//! after its own so that one binding array serves the whole instantiation.

use crate::lang::ast;
use crate::rete::compile::{CompileError, CompiledLhs, compile_lhs, constant};
use crate::rete::{Rule, Var};
use crate::wm::{Symbol, Symbols};

/// A value on a right-hand side, with variables resolved to numbers.
#[derive(Clone, Debug, PartialEq)]
pub enum RhsValue {
    /// A constant.
    Const(Symbol),
    /// A variable: bound by the left-hand side, or (if not) a new identifier made on first use.
    Var(Var),
    /// A function call.
    Call(String, Vec<RhsValue>),
}

/// Preference types, as the decider uses them.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum PrefType {
    /// `+`
    Acceptable,
    /// `!`
    Require,
    /// `-`
    Reject,
    /// `~`
    Prohibit,
    /// `>` unary
    Best,
    /// `<` unary
    Worst,
    /// `=` unary
    UnaryIndifferent,
    /// `= N` with a number
    NumericIndifferent,
    /// `= <o2>`
    BinaryIndifferent,
    /// `> <o2>`
    Better,
    /// `< <o2>`
    Worse,
    /// `&` (old Soar; kept but has no effect on decisions)
    Parallel,
}

impl PrefType {
    /// Number of preference types.
    pub const COUNT: usize = 12;

    /// Index for per-type tables.
    pub fn index(self) -> usize {
        self as usize
    }

    /// Whether the type takes a referent.
    pub fn is_binary(self) -> bool {
        matches!(
            self,
            PrefType::NumericIndifferent
                | PrefType::BinaryIndifferent
                | PrefType::Better
                | PrefType::Worse
        )
    }

    /// The symbol Soar prints for it.
    pub fn symbol(self) -> &'static str {
        match self {
            PrefType::Acceptable => "+",
            PrefType::Require => "!",
            PrefType::Reject => "-",
            PrefType::Prohibit => "~",
            PrefType::Best | PrefType::Better => ">",
            PrefType::Worst | PrefType::Worse => "<",
            PrefType::UnaryIndifferent
            | PrefType::NumericIndifferent
            | PrefType::BinaryIndifferent => "=",
            PrefType::Parallel => "&",
        }
    }
}

/// One right-hand-side action.
#[derive(Clone, Debug, PartialEq)]
pub enum Action {
    /// Make a preference `(id ^attr value type [referent])`.
    Make {
        /// Identifier.
        id: RhsValue,
        /// Attribute.
        attr: RhsValue,
        /// Value.
        value: RhsValue,
        /// Preference type.
        pref: PrefType,
        /// Referent of a binary preference.
        referent: Option<RhsValue>,
    },
    /// A standalone function call (`(write ...)`, `(halt)`).
    Call(String, Vec<RhsValue>),
}

/// Support a production declares.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DeclaredSupport {
    /// Decided per instantiation by Soar's rule.
    Undeclared,
    /// `:o-support`
    O,
    /// `:i-support`
    I,
}

/// A loaded production.
#[derive(Clone, Debug)]
pub struct Production {
    /// Its name.
    pub name: String,
    /// The source, for printing.
    pub ast: ast::Production,
    /// The compiled left-hand side.
    pub lhs: Rule,
    /// The actions, in order.
    pub actions: Vec<Action>,
    /// Total variable count: the left-hand side's plus right-hand-side-only ones.
    pub nvars: usize,
    /// The letter each variable names new identifiers with.
    pub letters: Vec<char>,
    /// Declared support.
    pub support: DeclaredSupport,
    /// `:interrupt`: stop after it fires.
    pub interrupt: bool,
    /// Number of times it fired.
    pub firings: u64,
    /// Some top-level condition may match a selected operator (`^operator`, not `+`, or
    /// a variable attribute): without one, Soar 9.6's rule gives no o-support, and the
    /// kernel classifies a match without computing its bindings.
    pub may_test_operator: bool,
    /// Where each variable a top-level positive pattern binds is read from: (pattern's
    /// position in the token, field 0–2, variable), so a firing's bindings are a few
    /// loads instead of a walk over every test.
    pub binders: Box<[(u16, u8, Var)]>,
    /// Where the identifiers of the `Make` actions come from, without repeats: what Soar's
    /// support rule compares with the selected operator (see `Agent::classify`), looked
    /// up once here instead of per match.
    pub action_ids: Box<[IdSource]>,
    /// The identifiers of the acceptable `^operator` preferences the actions make: an
    /// instantiation proposing an operator for a state is i-supported.
    pub proposes_on: Box<[IdSource]>,
}

/// Where an action's identifier comes from, for a match at hand.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum IdSource {
    /// A constant.
    Const(Symbol),
    /// Where a variable the left-hand side binds is first bound: the token's WME at
    /// position `.0`, field `.1` (0 id, 1 attribute, 2 value).
    Bound(u16, u8),
    /// A variable the left-hand side does not bind (a new identifier) or a function
    /// call: not a symbol of the match.
    Unknown,
}

impl IdSource {
    /// Its value for the match `wmes` (`None` for [`IdSource::Unknown`]).
    #[inline]
    pub fn value(self, wmes: &[crate::wm::WmeId], wm: &crate::wm::WorkingMemory) -> Option<Symbol> {
        match self {
            IdSource::Const(c) => Some(c),
            IdSource::Bound(p, f) => Some(wm.wme(wmes[p as usize]).field(f)),
            IdSource::Unknown => None,
        }
    }
}

impl Production {
    /// The variable bindings of a match `wmes` (the token, in rule order), sized for the
    /// right-hand side's variables too.
    pub fn bind(
        &self,
        wmes: &[crate::wm::WmeId],
        wm: &crate::wm::WorkingMemory,
    ) -> Vec<Option<Symbol>> {
        let mut b = Vec::new();
        self.bind_into(wmes, wm, &mut b);
        b
    }

    /// [`Production::bind`] into `b` (its old contents replaced), so that a caller firing
    /// many instantiations reuses one vector.
    pub fn bind_into(
        &self,
        wmes: &[crate::wm::WmeId],
        wm: &crate::wm::WorkingMemory,
        b: &mut Vec<Option<Symbol>>,
    ) {
        b.clear();
        b.resize(self.nvars.max(self.lhs.nvars as usize), None);
        for &(p, f, v) in self.binders.iter() {
            let w = wm.wme(wmes[p as usize]);
            b[v as usize] = Some(w.field(f));
        }
    }
}

/// Why a production could not be loaded.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ProductionError {
    /// The left-hand side cannot be matched.
    #[error(transparent)]
    Lhs(#[from] CompileError),
    /// An action's attribute path is empty.
    #[error("production {name}: an action has no attribute")]
    EmptyPath {
        /// Production name.
        name: String,
    },
    /// The right-hand side brings the production's variables past what a variable
    /// number holds.
    #[error("production {name} has {count} variables; at most {max}", max = Var::MAX)]
    TooManyVariables {
        /// Production name.
        name: String,
        /// Its variables, conditions' and actions' (paths count one per step).
        count: usize,
    },
}

struct RhsLowering<'a> {
    syms: &'a mut Symbols,
    lhs: &'a CompiledLhs,
    extra: Vec<(String, char)>,
    fresh: usize,
}

impl RhsLowering<'_> {
    fn var(&mut self, name: &str) -> Var {
        if let Some(&v) = self.lhs.vars.get(name) {
            return v;
        }
        let base = self.lhs.rule.nvars as usize;
        if let Some(i) = self.extra.iter().position(|(n, _)| n == name) {
            return (base + i) as Var;
        }
        let letter = name.trim_start_matches('<').chars().next().unwrap_or('i');
        self.extra.push((name.to_owned(), letter));
        (base + self.extra.len() - 1) as Var
    }

    fn fresh_var(&mut self, letter: char) -> Var {
        self.fresh += 1;
        let name = format!("<#rhs{}>", self.fresh);
        self.extra.push((name, letter));
        (self.lhs.rule.nvars as usize + self.extra.len() - 1) as Var
    }

    fn value(&mut self, v: &ast::RhsValue) -> RhsValue {
        match v {
            ast::RhsValue::Var(n) => RhsValue::Var(self.var(n)),
            ast::RhsValue::Const(c) => RhsValue::Const(constant(c, self.syms)),
            ast::RhsValue::Call(f) => RhsValue::Call(
                f.name.clone(),
                f.args.iter().map(|a| self.value(a)).collect(),
            ),
        }
    }

    fn letter_of(&self, v: &RhsValue) -> char {
        match v {
            RhsValue::Const(s) if let Some(i) = s.as_str_index() => {
                self.syms.text(i).chars().next().unwrap_or('i')
            }
            _ => 'i',
        }
    }

    fn make(
        &mut self,
        m: &ast::MakeAction,
        name: &str,
        out: &mut Vec<Action>,
    ) -> Result<(), ProductionError> {
        let id = self.value(&m.id);
        for a in &m.attrs {
            let mut cur = id.clone();
            let Some((last, steps)) = a.path.split_last() else {
                return Err(ProductionError::EmptyPath {
                    name: name.to_owned(),
                });
            };
            for step in steps {
                let attr = self.value(step);
                let next = self.fresh_var(self.letter_of(&attr));
                out.push(Action::Make {
                    id: cur.clone(),
                    attr,
                    value: RhsValue::Var(next),
                    pref: PrefType::Acceptable,
                    referent: None,
                });
                cur = RhsValue::Var(next);
            }
            let attr = self.value(last);
            for v in &a.values {
                let value = self.value(&v.value);
                if v.prefs.is_empty() {
                    out.push(Action::Make {
                        id: cur.clone(),
                        attr: attr.clone(),
                        value: value.clone(),
                        pref: PrefType::Acceptable,
                        referent: None,
                    });
                }
                for p in &v.prefs {
                    let referent = p.referent.as_ref().map(|r| self.value(r));
                    let pref = pref_type(p.kind, referent.is_some());
                    out.push(Action::Make {
                        id: cur.clone(),
                        attr: attr.clone(),
                        value: value.clone(),
                        pref,
                        referent,
                    });
                }
            }
        }
        Ok(())
    }
}

fn pref_type(k: ast::PrefKind, binary: bool) -> PrefType {
    use ast::PrefKind as K;
    match (k, binary) {
        (K::Acceptable, _) => PrefType::Acceptable,
        (K::Reject, _) => PrefType::Reject,
        (K::Require, _) => PrefType::Require,
        (K::Prohibit, _) => PrefType::Prohibit,
        (K::Better, false) => PrefType::Best,
        (K::Better, true) => PrefType::Better,
        (K::Worse, false) => PrefType::Worst,
        (K::Worse, true) => PrefType::Worse,
        (K::Indifferent, false) => PrefType::UnaryIndifferent,
        (K::Indifferent, true) => PrefType::BinaryIndifferent,
        (K::Parallel, _) => PrefType::Parallel,
    }
}

impl Production {
    /// Compile a parsed production.
    pub fn compile(p: &ast::Production, syms: &mut Symbols) -> Result<Production, ProductionError> {
        let lhs = compile_lhs(p, syms)?;
        let mut low = RhsLowering {
            syms,
            lhs: &lhs,
            extra: Vec::new(),
            fresh: 0,
        };
        let mut actions = Vec::new();
        for a in &p.actions {
            match a {
                ast::Action::Make(m) => low.make(m, &p.name, &mut actions)?,
                ast::Action::Call(f) => {
                    let args = f.args.iter().map(|a| low.value(a)).collect();
                    actions.push(Action::Call(f.name.clone(), args));
                }
            }
        }
        let extra = low.extra;
        let count = lhs.rule.var_names.len() + extra.len();
        if count > Var::MAX as usize {
            return Err(ProductionError::TooManyVariables {
                name: p.name.clone(),
                count,
            });
        }
        let mut letters: Vec<char> = lhs
            .rule
            .var_names
            .iter()
            .map(|n| n.trim_start_matches('<').chars().next().unwrap_or('i'))
            .collect();
        letters.extend(extra.iter().map(|(_, l)| *l));
        let support = if p.flags.contains(&ast::Flag::OSupport) {
            DeclaredSupport::O
        } else if p.flags.contains(&ast::Flag::ISupport) {
            DeclaredSupport::I
        } else {
            DeclaredSupport::Undeclared
        };
        let operator = syms.str("operator");
        let may_test_operator = lhs.rule.positives().any(|pat| {
            !pat.acceptable
                && pat.attr.iter().all(|t| match t {
                    crate::rete::cond::Test::Eq(crate::rete::cond::Operand::Const(a)) => {
                        *a == operator
                    }
                    _ => true,
                })
        });
        let mut binders = Vec::new();
        for (i, pat) in lhs.rule.positives().enumerate() {
            for (f, tests) in pat.fields().into_iter().enumerate() {
                for t in tests {
                    if let crate::rete::cond::Test::Eq(crate::rete::cond::Operand::Var(v)) = t {
                        binders.push((i as u16, f as u8, *v));
                    }
                }
            }
        }
        let source = |v: &RhsValue| match v {
            RhsValue::Const(c) => IdSource::Const(*c),
            RhsValue::Var(x) => binders
                .iter()
                .find(|b| b.2 == *x)
                .map_or(IdSource::Unknown, |&(p, f, _)| IdSource::Bound(p, f)),
            RhsValue::Call(..) => IdSource::Unknown,
        };
        let (mut action_ids, mut proposes_on) = (Vec::new(), Vec::new());
        for a in &actions {
            let Action::Make { id, attr, pref, .. } = a else {
                continue;
            };
            let src = source(id);
            if !action_ids.contains(&src) {
                action_ids.push(src);
            }
            if *pref == PrefType::Acceptable
                && *attr == RhsValue::Const(operator)
                && !proposes_on.contains(&src)
            {
                proposes_on.push(src);
            }
        }
        Ok(Production {
            action_ids: action_ids.into_boxed_slice(),
            proposes_on: proposes_on.into_boxed_slice(),
            binders: binders.into_boxed_slice(),
            may_test_operator,
            name: p.name.clone(),
            ast: p.clone(),
            nvars: letters.len(),
            letters,
            lhs: lhs.rule,
            actions,
            support,
            interrupt: p.flags.contains(&ast::Flag::Interrupt),
            firings: 0,
        })
    }
}
