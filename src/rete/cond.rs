//! The matcher's view of a production's left-hand side: patterns over WME fields with
//! variables numbered densely, negations and conjunctive negations.
//!
//! This is what both matchers (the RETE and the brute-force [`naive`](super::naive) one)
//! consume; `compile` lowers the parser's AST to it (dotted paths become chains of
//! patterns, several values per attribute several patterns, `-^a.b` a conjunctive
//! negation). Conditions form a set: their order carries no meaning (Soar reorders them),
//! so the RETE may choose its own join order.

use crate::wm::Symbol;

/// A variable of one rule, numbered from 0.
pub type Var = u16;

/// The right side of a test: a variable bound elsewhere, or a constant.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Operand {
    /// A variable.
    Var(Var),
    /// A constant.
    Const(Symbol),
}

/// A relational test's operator.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Rel {
    /// `<>`
    Ne,
    /// `<`
    Lt,
    /// `<=`
    Le,
    /// `>`
    Gt,
    /// `>=`
    Ge,
    /// `<=>`: same kind of symbol.
    SameType,
}

/// One test on one field.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum Test {
    /// Equality with a constant, or with a variable: the variable's binding. A variable is
    /// bound by its equality tests in positive patterns; inside a negation a variable that
    /// no positive pattern binds is local to the negation.
    Eq(Operand),
    /// A relational test against a variable or constant.
    Rel(Rel, Operand),
    /// `<< a b c >>`: the field is one of these constants.
    OneOf(Vec<Symbol>),
    /// The field is a state identifier (`(state <s> ...)`).
    Goal,
    /// The field is an impasse identifier (`(impasse <i> ...)`).
    Impasse,
}

/// The tests on one WME: a conjunction of tests per field.
#[derive(Clone, Debug, Default, PartialEq, Eq, Hash)]
pub struct Pattern {
    /// Tests on the identifier.
    pub id: Vec<Test>,
    /// Tests on the attribute.
    pub attr: Vec<Test>,
    /// Tests on the value.
    pub value: Vec<Test>,
    /// Match acceptable-preference WMEs (`+`) instead of ordinary ones.
    pub acceptable: bool,
}

impl Pattern {
    /// The three fields' tests, in WME order.
    pub fn fields(&self) -> [&[Test]; 3] {
        [&self.id, &self.attr, &self.value]
    }
}

/// One condition.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum Cond {
    /// Some WME must match.
    Pos(Pattern),
    /// No WME may match (given the bindings of the positive conditions).
    Neg(Pattern),
    /// The conjunction must have no match (a conjunctive negation).
    Ncc(Vec<Cond>),
}

/// A compiled left-hand side.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct Rule {
    /// The production's name (for traces and errors).
    pub name: String,
    /// The conditions.
    pub conds: Vec<Cond>,
    /// Number of variables (named and generated); `Var`s are below this.
    pub nvars: u16,
    /// Names of the variables, `<s>` style; generated ones are named `<#N>`.
    pub var_names: Vec<String>,
}

impl Rule {
    /// The positive patterns at the top level, in order: an instantiation's WMEs are
    /// reported in this order.
    pub fn positives(&self) -> impl Iterator<Item = &Pattern> {
        self.conds.iter().filter_map(|c| match c {
            Cond::Pos(p) => Some(p),
            _ => None,
        })
    }

    /// For each variable, whether a top-level positive pattern binds it.
    pub fn bound_vars(&self) -> Vec<bool> {
        let mut bound = vec![false; self.nvars as usize];
        for p in self.positives() {
            for f in p.fields() {
                for t in f {
                    if let Test::Eq(Operand::Var(v)) = t {
                        bound[*v as usize] = true;
                    }
                }
            }
        }
        bound
    }
}
