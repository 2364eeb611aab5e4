//! The abstract syntax of Soar rule files: productions and file commands, with source spans.
//!
//! # Brief overview
//! A parsed file is a list of [`Item`]s: a [`Production`] (`sp {...}`) or a [`Command`]
//! (`source`, `multi-attributes`, `srand`, ...). Productions keep Soar's own shape: a
//! left-hand side of [`Condition`]s, each an [`IdConditions`] (`(<s> ^a <x> ^b.c 3)`),
//! a negation or a conjunctive negation, and a right-hand side of [`Action`]s.
//! Nothing here is interpreted: dotted paths, several values per attribute and
//! function calls are kept as written, so the pretty-printer gives back canonical
//! Soar text and `parse(print(ast)) == ast`. Lowering to the RETE's conditions happens
//! in `rete::compile`.
//!
//! Spans are ignored by `PartialEq` (see [`Span`]) so that ASTs compare by meaning.

use serde::{Deserialize, Serialize};

/// A byte range in one source file. Two spans always compare equal, so that an AST
/// parsed from pretty-printed text equals the original: positions are for diagnostics,
/// not for meaning.
#[derive(Clone, Copy, Debug, Default, Serialize, Deserialize)]
pub struct Span {
    /// Byte offset of the first character.
    pub start: usize,
    /// Byte offset one past the last character.
    pub end: usize,
}

impl Span {
    /// A span from `start` to `end` (byte offsets).
    pub fn new(start: usize, end: usize) -> Span {
        Span { start, end }
    }
}

impl PartialEq for Span {
    fn eq(&self, _: &Span) -> bool {
        true
    }
}

/// One top-level item of a rule file, in file order.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Item {
    /// `sp {...}`, or one production expanded from a `gp {...}` template.
    Production(Production),
    /// Any other command, with its words as written.
    Command(Command),
}

/// A file command such as `multi-attributes disk 7` or `source helpers.soar`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Command {
    /// The command word (`source`, `srand`, `decide`, ...).
    pub name: String,
    /// The remaining words, unquoted (`{...}` and `"..."` arguments without their delimiters).
    pub args: Vec<Word>,
    /// The whole command.
    pub span: Span,
}

/// One word of a command, with its position.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Word {
    /// The text of the word.
    pub text: String,
    /// Where it stands.
    pub span: Span,
}

/// The support a production asks for (`:o-support`, `:i-support`), or another flag.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Flag {
    /// `:o-support`: every action is o-supported.
    OSupport,
    /// `:i-support`: every action is i-supported.
    ISupport,
    /// `:default`: a default-knowledge production.
    Default,
    /// `:interrupt`: stop the run when it fires.
    Interrupt,
    /// `:chunk`: marked as a chunk.
    Chunk,
    /// `:template`: a reinforcement-learning template.
    Template,
}

/// A production: `sp {name "doc" :flags LHS --> RHS}`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Production {
    /// The production's name.
    pub name: String,
    /// Where the name stands.
    pub name_span: Span,
    /// The documentation string, if any.
    pub doc: Option<String>,
    /// Flags, in order.
    pub flags: Vec<Flag>,
    /// The conditions (left-hand side), in order.
    pub conditions: Vec<Condition>,
    /// The actions (right-hand side), in order.
    pub actions: Vec<Action>,
    /// The whole production, `sp` to the closing brace.
    pub span: Span,
}

/// One condition of a left-hand side.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Condition {
    /// `(<id> ^attr value ...)`: must match.
    Positive(IdConditions),
    /// `-(<id> ^attr value ...)`: must not match.
    Negative(IdConditions),
    /// `-{ cond ... }`: the conjunction must not match (a conjunctive negation, NCC).
    Ncc {
        /// The conditions of the conjunction.
        conditions: Vec<Condition>,
        /// The whole `-{ ... }`.
        span: Span,
    },
    /// `{ cond ... }`: a positive group, the same as writing its conditions in place.
    Group {
        /// The grouped conditions.
        conditions: Vec<Condition>,
        /// The whole `{ ... }`.
        span: Span,
    },
}

/// Whether a condition starts with `state` or `impasse`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum GoalTest {
    /// `(<id> ...)`: any identifier.
    None,
    /// `(state <s> ...)`: the identifier must be a state (goal).
    State,
    /// `(impasse <i> ...)`: the identifier must be an impasse (kept for old agents).
    Impasse,
}

/// The tests on one identifier: `(state <s> ^a 1 -^b ^c.d <x> <y>)`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct IdConditions {
    /// `state`, `impasse` or neither.
    pub goal: GoalTest,
    /// The test on the identifier field (usually a variable).
    pub id: Test,
    /// The attribute tests, in order.
    pub attrs: Vec<AttrTests>,
    /// The whole parenthesised condition.
    pub span: Span,
}

/// `^a.b.c v1 v2` or `-^a v`: an attribute path and its value tests.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct AttrTests {
    /// `-^...`: this attribute test is negated.
    pub negated: bool,
    /// The path: one test per dotted step (`^a.b` is two steps).
    pub path: Vec<Test>,
    /// The value tests; empty means "any value" (`^attr` alone).
    pub values: Vec<ValueTest>,
    /// From `^` (or `-^`) to the last value.
    pub span: Span,
}

/// A value test with an optional acceptable-preference marker (`^operator <o> +`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ValueTest {
    /// The test on the value.
    pub test: Test,
    /// `+` follows: match the acceptable-preference WME instead of the selected one.
    pub acceptable: bool,
}

/// A test on one field of a WME.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Test {
    /// `<x>`: bind, or test equality with an earlier binding.
    Var(String),
    /// A constant: equality.
    Const(Constant),
    /// `<> <x>`, `> 3`, `<=> <y>`, ...: a relational test against a variable or constant.
    Relation(Relation, Operand),
    /// `<< a b c >>`: one of these constants.
    Disjunction(Vec<Constant>),
    /// `{ <x> > 3 }`: all of these tests.
    Conjunction(Vec<Test>),
}

/// The right operand of a relational test.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Operand {
    /// A variable bound elsewhere.
    Var(String),
    /// A constant.
    Const(Constant),
}

/// Soar's relational tests.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Relation {
    /// `=` (explicit equality).
    Eq,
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
    /// `<=>`: same type (both identifiers, both integers, ...).
    SameType,
}

/// A constant symbol.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Constant {
    /// A string symbol: `foo`, `*yes*`, `|with spaces|` (stored unquoted).
    Symbol(String),
    /// An integer: `3`, `-12`.
    Int(i64),
    /// A float: `.5`, `-1.5e3`.
    Float(f64),
}

/// One action of a right-hand side.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Action {
    /// `(<id> ^attr value prefs ...)`: make preferences (and so WMEs).
    Make(MakeAction),
    /// A standalone function call: `(write ...)`, `(halt)`.
    Call(FunctionCall),
}

/// `(<id> ^a.b value prefs ^c v2 ...)`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MakeAction {
    /// The identifier (a variable, or a function call yielding one).
    pub id: RhsValue,
    /// The attribute-value parts, in order.
    pub attrs: Vec<AttrMake>,
    /// The whole parenthesised action.
    pub span: Span,
}

/// `^a.b v1 + v2 > <o>`: a path and the values made for it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct AttrMake {
    /// The attribute path (`^a.b.c` is three steps; the last one gets the values).
    pub path: Vec<RhsValue>,
    /// The values with their preferences.
    pub values: Vec<ValueMake>,
    /// From `^` to the last value or preference.
    pub span: Span,
}

/// A value and the preferences written after it (`<o> + =`, `<o> > <o2>`, `3 = 0.7`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ValueMake {
    /// The value.
    pub value: RhsValue,
    /// The preferences; empty means a plain acceptable preference (a WME).
    pub prefs: Vec<PrefSpec>,
}

/// A preference written after a value.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PrefSpec {
    /// Which preference.
    pub kind: PrefKind,
    /// The referent of a binary preference (`> <o2>`, `= 0.7`); `None` for unary.
    pub referent: Option<RhsValue>,
}

/// Soar's preference types, as written on a right-hand side.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum PrefKind {
    /// `+`
    Acceptable,
    /// `-`
    Reject,
    /// `!`
    Require,
    /// `~`
    Prohibit,
    /// `>`: best (unary) or better (binary).
    Better,
    /// `<`: worst (unary) or worse (binary).
    Worse,
    /// `=`: indifferent (unary), binary indifferent, or numeric indifferent when the referent
    /// is a number.
    Indifferent,
    /// `&`: parallel (old Soar; accepted and kept).
    Parallel,
}

/// A value on a right-hand side.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum RhsValue {
    /// `<x>`: a variable; unbound ones make new identifiers.
    Var(String),
    /// A constant.
    Const(Constant),
    /// `(name args ...)`: a function call whose result is the value.
    Call(FunctionCall),
}

/// A right-hand-side function call.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FunctionCall {
    /// The function's name (`write`, `+`, `concat`, ...).
    pub name: String,
    /// The arguments.
    pub args: Vec<RhsValue>,
    /// The whole call.
    pub span: Span,
}
