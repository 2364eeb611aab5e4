//! Which attributes the productions keep single-valued, and which they use as control
//! flags: hints for the matcher's join order, read off the productions' actions.
//!
//! The RETE cannot know how many values an attribute has per object, so its planner takes
//! following an attribute from a known object for a fan-out of a few (Soar's
//! `multi-attributes` declares more). Yet most attributes of real agents hold one value —
//! a seating's `^id`, a counter's `^c`, a hold's `^on` — and a planner that thinks each a
//! fan-out of several leaves them to the end of a chain, where partial matches are most
//! numerous (Manners' `find-seating` built three levels of 826,000 tokens each for them,
//! where one level after the seating is bound holds 8,000). The actions say more: an
//! attribute that every action makes only as one value on an identifier the action itself
//! creates, or as the replacement of a value the same action removes, starts single-valued
//! and stays so through the productions.
//!
//! The same reading finds control flags: an attribute that actions step between constants
//! on one object (`(<ctx> ^state start - ^state assign_seats)`). A condition testing one
//! against a constant holds for a phase, then not; joined first (it is the cheapest
//! check), each flip rebuilds every partial match below it, so the planner tests it last
//! (Manners' `find-seating` made 1.39 million tokens for its 97,000 matches that way;
//! with the phase tested last, 0.34 million).
//!
//! What the productions do not make is not seen: the architecture's own WMEs (`^item`,
//! `^superstate`, ...: the agent never takes those attributes as single, see
//! `ArchNames::is_state_attribute`) and what an environment puts on the input link. So the result only ever orders joins; a wrong guess
//! costs partial matches, never matches.

use super::production::{Action, PrefType, Production, RhsValue};
use crate::rete::cond::{Cond, Operand, Test};
use crate::rete::store::FxMap;
use crate::wm::{Symbol, Symbols};
use std::borrow::Cow;

/// What the productions seen so far do with each attribute, by the attribute's text (so
/// that a look at productions not yet loaded interns nothing in the agent's symbols).
#[derive(Clone, Debug, Default)]
pub(crate) struct AttrValues {
    /// Per attribute made by some action: whether every such action keeps it single-valued.
    made: FxMap<String, bool>,
    /// Some action makes an attribute given by a variable or a function: any attribute may
    /// get several values, and nothing is taken as single-valued.
    any: bool,
    /// Per attribute: the constants actions set it to while removing a value of it from
    /// the same object (`(<ctx> ^state start - ^state assign_seats)`). Two or more make
    /// the attribute a control flag: its value steps between constants while its object
    /// stays, so a test of it against a constant holds only for a while.
    flag_values: FxMap<String, Vec<Symbol>>,
}

impl AttrValues {
    /// Note the actions of `p` (compiled against `syms`). Noting a production twice changes
    /// nothing.
    pub(crate) fn note(&mut self, p: &Production, syms: &Symbols) {
        // Per (identifier variable, attribute): values made, values removed.
        let mut per: Vec<(u16, Symbol, u32, u32)> = Vec::new();
        for a in &p.actions {
            let Action::Make { id, attr, pref, .. } = a else {
                continue;
            };
            let adds = *pref == PrefType::Acceptable;
            let removes = *pref == PrefType::Reject;
            if !adds && !removes {
                continue;
            }
            let RhsValue::Const(attr) = attr else {
                if adds {
                    self.any = true;
                }
                continue;
            };
            match id {
                RhsValue::Var(v) => match per.iter_mut().find(|e| e.0 == *v && e.1 == *attr) {
                    Some(e) => {
                        e.2 += u32::from(adds);
                        e.3 += u32::from(removes);
                    }
                    None => per.push((*v, *attr, u32::from(adds), u32::from(removes))),
                },
                // A value made on an identifier computed by a function: anything goes.
                _ if adds => self.set(syms, *attr, false),
                _ => {}
            }
        }
        // The constants set on an object whose old value of the same attribute goes.
        for a in &p.actions {
            let Action::Make {
                id: RhsValue::Var(v),
                attr: RhsValue::Const(attr),
                value: RhsValue::Const(value),
                pref: PrefType::Acceptable,
                ..
            } = a
            else {
                continue;
            };
            if per.iter().any(|e| e.0 == *v && e.1 == *attr && e.3 > 0) {
                let values = self
                    .flag_values
                    .entry(text(syms, *attr).into_owned())
                    .or_default();
                if !values.contains(value) {
                    values.push(*value);
                }
            }
        }
        let lhs_vars = p.lhs.nvars;
        for (v, attr, adds, removes) in per {
            if adds == 0 {
                continue;
            }
            // An identifier the right-hand side creates is new at every firing.
            let new_object = v >= lhs_vars;
            self.set(syms, attr, adds == 1 && (new_object || removes > 0));
        }
    }

    /// Record one action's verdict on `attr`: single-valued only while every one says so.
    fn set(&mut self, syms: &Symbols, attr: Symbol, single: bool) {
        let key = text(syms, attr);
        match self.made.get_mut(key.as_ref()) {
            Some(e) => *e = *e && single,
            None => {
                self.made.insert(key.into_owned(), single);
            }
        }
    }

    /// Whether the productions noted step `attr` between constants (a control flag).
    pub(crate) fn is_flag(&self, syms: &Symbols, attr: Symbol) -> bool {
        self.flag_values
            .get(text(syms, attr).as_ref())
            .is_some_and(|v| v.len() >= 2)
    }

    /// Whether the productions noted keep `attr` single-valued.
    pub(crate) fn is_single(&self, syms: &Symbols, attr: Symbol) -> bool {
        !self.any && self.made.get(text(syms, attr).as_ref()) == Some(&true)
    }
}

/// An attribute's text, the key it is known by here.
fn text(syms: &Symbols, attr: Symbol) -> Cow<'_, str> {
    match attr.as_str_index() {
        Some(i) => Cow::Borrowed(syms.text(i)),
        None => Cow::Owned(syms.to_text(attr)),
    }
}

/// The constant attributes `p`'s conditions test, at any depth, each once.
pub(crate) fn tested_attributes(p: &Production) -> Vec<Symbol> {
    fn walk(cs: &[Cond], out: &mut Vec<Symbol>) {
        for c in cs {
            match c {
                Cond::Pos(p) | Cond::Neg(p) => {
                    for t in &p.attr {
                        if let Test::Eq(Operand::Const(a)) = t
                            && !out.contains(a)
                        {
                            out.push(*a);
                        }
                    }
                }
                Cond::Ncc(cs) => walk(cs, out),
            }
        }
    }
    let mut out = Vec::new();
    walk(&p.lhs.conds, &mut out);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn values_of(src: &str) -> (AttrValues, Symbols) {
        let loaded = crate::lang::load::load_str("<t>", src, &Default::default());
        assert!(!loaded.has_errors(), "{:?}", loaded.diagnostics);
        let mut syms = Symbols::new();
        let mut v = AttrValues::default();
        for item in &loaded.items {
            if let crate::lang::load::LoadedItem::Production { production, .. } = item {
                let p = Production::compile(production, &mut syms).expect("compiles");
                v.note(&p, &syms);
            }
        }
        (v, syms)
    }

    /// The join order an agent loading `src` gives production `rule`.
    fn planned(src: &str, rule: &str) -> String {
        let mut agent = crate::kernel::Agent::new(1);
        let diags = agent.load_text(src);
        assert!(diags.is_empty(), "{diags:?}");
        agent.describe(rule).expect("a RETE describes its rules")
    }

    /// Where `what` appears in `order`.
    fn position(order: &str, what: &str) -> usize {
        order
            .find(what)
            .unwrap_or_else(|| panic!("{what} in {order}"))
    }

    fn single(v: &AttrValues, syms: &Symbols, attr: &str) -> bool {
        let mut syms = syms.clone();
        let a = syms.str(attr);
        v.is_single(&syms, a)
    }

    #[test]
    fn made_on_new_objects_or_replaced_is_single_and_added_to_old_objects_is_not() {
        let (v, syms) = values_of(
            "sp {a (state <s> ^operator.name go ^counter <k>) (<k> ^c <c>)
                 --> (<s> ^seating <st>) (<st> ^id 1 ^tag x ^tag y) (<k> ^c <c> - ^c (+ <c> 1))
                     (<s> ^note here)}
             sp {b (state <s> ^seating <st>) --> (<st> ^chosen yes)}",
        );
        assert!(single(&v, &syms, "id"), "one value on a new object");
        assert!(single(&v, &syms, "c"), "a value replacing the one removed");
        assert!(!single(&v, &syms, "tag"), "two values on one new object");
        assert!(
            !single(&v, &syms, "seating"),
            "added to the state, which exists already"
        );
        assert!(
            !single(&v, &syms, "chosen"),
            "added to an object the conditions found"
        );
        assert!(!single(&v, &syms, "note"));
        assert!(!single(&v, &syms, "never-made"), "nothing is known of it");
    }

    #[test]
    fn an_attribute_stepped_between_constants_is_a_control_flag() {
        let (v, syms) = values_of(
            "sp {a (state <s> ^context <c>) (<c> ^state start)
                 --> (<c> ^state start - ^state assign)}
             sp {b (state <s> ^context <c>) (<c> ^state assign)
                 --> (<c> ^state assign - ^state done)}
             sp {c (state <s> ^column <k>) (<k> ^next nil)
                 --> (<k> ^next nil - ^next <n>) (<n> ^next nil)}
             sp {d (state <s> ^count <k>) (<k> ^c <c>) --> (<k> ^c <c> - ^c (+ <c> 1))}
             sp {e (state <s> ^seating <t>) --> (<t> ^done yes) (<s> ^mode on)}
             sp {f (state <s> ^seating <t>) (<t> ^done yes) --> (<t> ^done yes - ^done no)}",
        );
        let flag = |a: &str| {
            let mut syms = syms.clone();
            let a = syms.str(a);
            v.is_flag(&syms, a)
        };
        assert!(flag("state"), "set to start, assign and done in place");
        assert!(!flag("next"), "replaced by a new object: one constant only");
        assert!(!flag("c"), "replaced by a computed value");
        assert!(
            !flag("done"),
            "one constant set in place (yes is made only on objects as they are made)"
        );
        assert!(!flag("mode"), "made, never removed");
    }

    #[test]
    fn one_multi_valued_maker_spoils_an_attribute_and_a_variable_attribute_spoils_all() {
        let (v, syms) = values_of(
            "sp {a (state <s> ^superstate nil) --> (<s> ^thing <t>) (<t> ^size 1)}
             sp {b (state <s> ^thing <t>) --> (<t> ^size 2)}",
        );
        assert!(
            !single(&v, &syms, "size"),
            "rule b adds a second size to an existing thing"
        );
        let (v, syms) = values_of(
            "sp {a (state <s> ^superstate nil) --> (<s> ^thing <t>) (<t> ^size 1)}
             sp {b (state <s> ^attr <a>) --> (<s> ^<a> 2)}",
        );
        assert!(
            !single(&v, &syms, "size"),
            "rule b may make any attribute on any object"
        );
    }

    #[test]
    fn load_plans_a_proposal_knowing_the_rules_after_it() {
        // The proposal tests `^id` before any rule that makes it is loaded; `load` looks at
        // the whole file first, so `^id` (one per seating, made on new seatings only) is
        // joined right after the seating, ahead of the guests found by name.
        let order = planned(
            "sp {propose (state <s> ^seating <st>) (<st> ^name2 <n>) (<g> ^name <n>)
                          (<st> ^id <i>) (<s> ^guest <g>)
                 --> (<s> ^operator <o> +) (<o> ^name seat ^seat <i>)}
             sp {apply (state <s> ^operator <o>) (<o> ^name seat)
                 --> (<s> ^seating <st>) (<st> ^id 1 ^name2 ann)}",
            "propose",
        );
        let at = |what: &str| position(&order, what);
        assert!(at("^id <i>") < at("^name <n>"), "{order}");
    }

    #[test]
    fn a_proposal_tests_its_phase_flag_last() {
        // Miss Manners' shape: the context steps between phases; the proposal's chain over
        // seatings and guests is kept while the phase changes, and only the last join
        // (the phase test) is redone.
        let order = planned(
            "sp {propose (state <s> ^context <c> ^seating <st>) (<c> ^state assign)
                          (<st> ^name2 <n>) (<g> ^name <n>) (<s> ^guest <g>)
                 --> (<s> ^operator <o> +) (<o> ^name seat ^guest <g>)}
             sp {apply (state <s> ^operator.name seat ^context <c>)
                 --> (<c> ^state assign - ^state check)}
             sp {back (state <s> ^operator.name back ^context <c>)
                 --> (<c> ^state check - ^state assign)}",
            "propose",
        );
        let at = |what: &str| position(&order, what);
        assert!(at("^state assign") > at("(<g> ^name <n>)"), "{order}");
        // `print --internal` says why the check sits at the end.
        assert!(
            order.contains("(<c> ^state assign)  hash id=<c>  control flag"),
            "{order}"
        );
    }

    #[test]
    fn the_architectures_state_attributes_are_never_taken_as_single() {
        // `^item` is made here only as one value on a new object, but the architecture
        // gives an impasse state one `^item` per candidate: following it stays a fan-out.
        let order = planned(
            "sp {make (state <s> ^superstate nil) --> (<s> ^box <b>) (<b> ^item 1 ^size 2)}
             sp {test (state <s> ^box <b>) (<b> ^item <i>) (<b> ^size <z>) (<x> ^size <z>)
                      (<s> ^other <x>)
                 --> (write <i>)}",
            "test",
        );
        let at = |what: &str| position(&order, what);
        // `^size` (single) is joined before the value lookup, `^item` (a fan-out) after it.
        assert!(at("(<b> ^size") < at("(<x> ^size"), "{order}");
        assert!(at("(<b> ^item") > at("(<x> ^size"), "{order}");
    }
}
