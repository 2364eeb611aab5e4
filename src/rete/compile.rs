//! Lowering the parser's conditions to the matcher's [`Rule`]: dotted paths become chains
//! of patterns through generated variables, several values per attribute become several
//! patterns, `-^a.b` and multi-pattern negations become conjunctive negations, and groups
//! are flattened. Variables are numbered in order of first appearance.

use super::cond::{Cond, Operand, Pattern, Rel, Rule, Test, Var};
use crate::lang::ast;
use crate::wm::{Symbol, Symbols};
use std::collections::HashMap;

/// Why a left-hand side cannot be matched.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CompileError {
    /// A relational test names a variable that nothing binds in its scope.
    #[error("variable {var} is tested with {rel} but never bound by a positive condition")]
    UnboundTest {
        /// The variable, `<x>` style.
        var: String,
        /// The relation, as written.
        rel: String,
        /// Where the production stands.
        span: ast::Span,
    },
    /// No positive condition at the top level.
    #[error("production {name} has no positive condition")]
    NoPositive {
        /// The production's name.
        name: String,
        /// Where the production stands.
        span: ast::Span,
    },
    /// More variables than a variable number holds (an attribute path of 65,536 steps
    /// names a variable per step).
    #[error("production {name} has {count} variables in its conditions; at most {max}", max = Var::MAX)]
    TooManyVariables {
        /// The production's name.
        name: String,
        /// Its variables (paths count one per step).
        count: usize,
        /// Where the production stands.
        span: ast::Span,
    },
}

/// A compiled left-hand side with the map from variable names to numbers, which the
/// right-hand side needs.
#[derive(Clone, Debug)]
pub struct CompiledLhs {
    /// The rule.
    pub rule: Rule,
    /// Named variables (`<s>`, without brackets kept as written) to their numbers.
    pub vars: HashMap<String, Var>,
}

/// Convert a constant of the AST to a symbol.
pub fn constant(c: &ast::Constant, syms: &mut Symbols) -> Symbol {
    match c {
        ast::Constant::Symbol(s) => syms.str(s),
        ast::Constant::Int(i) => Symbol::int(*i),
        ast::Constant::Float(f) => Symbol::float(*f),
    }
}

struct Lowering<'a> {
    syms: &'a mut Symbols,
    vars: HashMap<String, Var>,
    names: Vec<String>,
}

impl Lowering<'_> {
    fn named(&mut self, name: &str) -> Var {
        if let Some(&v) = self.vars.get(name) {
            return v;
        }
        let v = self.names.len() as Var;
        self.names.push(name.to_owned());
        self.vars.insert(name.to_owned(), v);
        v
    }

    fn fresh(&mut self) -> Var {
        let v = self.names.len() as Var;
        self.names.push(format!("<#{v}>"));
        v
    }

    fn operand(&mut self, o: &ast::Operand) -> Operand {
        match o {
            ast::Operand::Var(n) => Operand::Var(self.named(n)),
            ast::Operand::Const(c) => Operand::Const(constant(c, self.syms)),
        }
    }

    fn test(&mut self, t: &ast::Test, out: &mut Vec<Test>) {
        match t {
            ast::Test::Var(n) => out.push(Test::Eq(Operand::Var(self.named(n)))),
            ast::Test::Const(c) => out.push(Test::Eq(Operand::Const(constant(c, self.syms)))),
            ast::Test::Relation(r, o) => {
                let o = self.operand(o);
                out.push(match r {
                    ast::Relation::Eq => Test::Eq(o),
                    ast::Relation::Ne => Test::Rel(Rel::Ne, o),
                    ast::Relation::Lt => Test::Rel(Rel::Lt, o),
                    ast::Relation::Le => Test::Rel(Rel::Le, o),
                    ast::Relation::Gt => Test::Rel(Rel::Gt, o),
                    ast::Relation::Ge => Test::Rel(Rel::Ge, o),
                    ast::Relation::SameType => Test::Rel(Rel::SameType, o),
                });
            }
            ast::Test::Disjunction(cs) => {
                let cs = cs.iter().map(|c| constant(c, self.syms)).collect();
                out.push(Test::OneOf(cs));
            }
            ast::Test::Conjunction(ts) => {
                for t in ts {
                    self.test(t, out);
                }
            }
        }
    }

    fn tests(&mut self, t: &ast::Test) -> Vec<Test> {
        let mut out = Vec::new();
        self.test(t, &mut out);
        out
    }

    /// The patterns of one `(id ^a ... )`, appended to `out` (negated attribute tests as
    /// negations or NCCs).
    fn id_conditions(&mut self, c: &ast::IdConditions, out: &mut Vec<Cond>) {
        let mut id = self.tests(&c.id);
        match c.goal {
            ast::GoalTest::State => id.push(Test::Goal),
            ast::GoalTest::Impasse => id.push(Test::Impasse),
            ast::GoalTest::None => {}
        }
        if c.attrs.is_empty() {
            out.push(Cond::Pos(Pattern {
                id,
                attr: vec![],
                value: vec![],
                acceptable: false,
            }));
            return;
        }
        for a in &c.attrs {
            let mut chain = Vec::new();
            let mut cur = id.clone();
            let (last, steps) = a.path.split_last().expect("an attribute path has a step");
            for step in steps {
                let next = self.fresh();
                let attr = self.tests(step);
                chain.push(Cond::Pos(Pattern {
                    id: cur,
                    attr,
                    value: vec![Test::Eq(Operand::Var(next))],
                    acceptable: false,
                }));
                cur = vec![Test::Eq(Operand::Var(next))];
            }
            let attr = self.tests(last);
            let values: Vec<(Vec<Test>, bool)> = if a.values.is_empty() {
                vec![(vec![], false)]
            } else {
                a.values
                    .iter()
                    .map(|v| (self.tests(&v.test), v.acceptable))
                    .collect()
            };
            if a.negated {
                for (value, acceptable) in values {
                    let mut conds = chain.clone();
                    conds.push(Cond::Pos(Pattern {
                        id: cur.clone(),
                        attr: attr.clone(),
                        value,
                        acceptable,
                    }));
                    out.push(negate(conds));
                }
            } else {
                out.extend(chain);
                for (value, acceptable) in values {
                    out.push(Cond::Pos(Pattern {
                        id: cur.clone(),
                        attr: attr.clone(),
                        value,
                        acceptable,
                    }));
                }
            }
        }
    }

    fn conditions(&mut self, cs: &[ast::Condition], out: &mut Vec<Cond>) {
        for c in cs {
            match c {
                ast::Condition::Positive(ic) => self.id_conditions(ic, out),
                ast::Condition::Negative(ic) => {
                    let mut inner = Vec::new();
                    self.id_conditions(ic, &mut inner);
                    out.push(negate(inner));
                }
                ast::Condition::Ncc { conditions, .. } => {
                    let mut inner = Vec::new();
                    self.conditions(conditions, &mut inner);
                    out.push(Cond::Ncc(inner));
                }
                ast::Condition::Group { conditions, .. } => self.conditions(conditions, out),
            }
        }
    }
}

/// The negation of a conjunction: a single negated pattern where it is one pattern.
fn negate(mut conds: Vec<Cond>) -> Cond {
    if conds.len() == 1
        && let Cond::Pos(_) = &conds[0]
        && let Some(Cond::Pos(p)) = conds.pop()
    {
        return Cond::Neg(p);
    }
    Cond::Ncc(conds)
}

/// Lower a production's conditions.
pub fn compile_lhs(p: &ast::Production, syms: &mut Symbols) -> Result<CompiledLhs, CompileError> {
    let mut l = Lowering {
        syms,
        vars: HashMap::new(),
        names: Vec::new(),
    };
    let mut conds = Vec::new();
    l.conditions(&p.conditions, &mut conds);
    if l.names.len() > Var::MAX as usize {
        return Err(CompileError::TooManyVariables {
            name: p.name.clone(),
            count: l.names.len(),
            span: p.span,
        });
    }
    let rule = Rule {
        name: p.name.clone(),
        conds,
        nvars: l.names.len() as u16,
        var_names: l.names,
    };
    if rule.positives().next().is_none() {
        return Err(CompileError::NoPositive {
            name: p.name.clone(),
            span: p.span,
        });
    }
    check_scopes(&rule, p.span)?;
    Ok(CompiledLhs { rule, vars: l.vars })
}

/// Every relational test's variable must be bound in its scope: by a top-level positive
/// pattern, or by an equality test inside the same negation.
fn check_scopes(rule: &Rule, span: ast::Span) -> Result<(), CompileError> {
    let top = rule.bound_vars();
    for c in &rule.conds {
        check_cond(rule, c, &top, span)?;
    }
    Ok(())
}

fn eq_vars(conds: &[Cond], bound: &mut [bool], positive_only: bool) {
    for c in conds {
        let p = match c {
            Cond::Pos(p) => p,
            Cond::Neg(p) if !positive_only => p,
            _ => continue,
        };
        for f in p.fields() {
            for t in f {
                if let Test::Eq(Operand::Var(v)) = t {
                    bound[*v as usize] = true;
                }
            }
        }
    }
}

fn check_cond(rule: &Rule, c: &Cond, scope: &[bool], span: ast::Span) -> Result<(), CompileError> {
    let check_pattern = |p: &Pattern, scope: &[bool]| -> Result<(), CompileError> {
        for f in p.fields() {
            for t in f {
                if let Test::Rel(r, Operand::Var(v)) = t
                    && !scope[*v as usize]
                {
                    return Err(CompileError::UnboundTest {
                        var: rule.var_names[*v as usize].clone(),
                        rel: format!("{r:?}"),
                        span,
                    });
                }
            }
        }
        Ok(())
    };
    match c {
        Cond::Pos(p) => check_pattern(p, scope),
        Cond::Neg(p) => {
            let mut inner = scope.to_vec();
            eq_vars(std::slice::from_ref(c), &mut inner, false);
            check_pattern(p, &inner)
        }
        Cond::Ncc(cs) => {
            let mut inner = scope.to_vec();
            eq_vars(cs, &mut inner, true);
            for c in cs {
                check_cond(rule, c, &inner, span)?;
            }
            Ok(())
        }
    }
}
