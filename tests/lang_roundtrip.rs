//! The pretty-printer and the parsers against generated ASTs:
//! - `parse(print(ast)) == ast` for every production the grammar can express (spans compare
//!   equal by design);
//! - the fast hand-written parser and the pest grammar build the same AST for the printed text.
//!
//! Case counts follow `PROPTEST_CASES` (default 1,000 here).

use cognicell::lang::ast::*;
use cognicell::lang::{BodyParser, parse_body_with, parse_str, print};
use proptest::prelude::*;

fn cases() -> u32 {
    std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1000)
}

fn sp() -> Span {
    Span::default()
}

fn var() -> impl Strategy<Value = String> {
    "[a-z][a-z0-9*-]{0,5}"
}

fn symbol() -> impl Strategy<Value = String> {
    prop_oneof![
        4 => "[a-z*][a-z0-9*:?/$%-]{0,7}",
        1 => "[A-Za-z][0-9]{1,3}",
        1 => "[ -~]{0,8}",
        1 => Just("state".to_string()),
        1 => Just("+".to_string()),
        1 => "[é中|\\\\ ]{1,3}",
    ]
}

fn constant() -> impl Strategy<Value = Constant> {
    prop_oneof![
        3 => symbol().prop_map(Constant::Symbol),
        1 => any::<i64>().prop_map(Constant::Int),
        1 => any::<f64>()
            .prop_filter("finite", |f| f.is_finite())
            .prop_map(Constant::Float),
        1 => (-1000i32..1000, 0u32..4).prop_map(|(m, e)| Constant::Float(m as f64 / 10f64.powi(e as i32))),
    ]
}

fn relation() -> impl Strategy<Value = Relation> {
    prop_oneof![
        Just(Relation::Eq),
        Just(Relation::Ne),
        Just(Relation::Lt),
        Just(Relation::Le),
        Just(Relation::Gt),
        Just(Relation::Ge),
        Just(Relation::SameType),
    ]
}

fn simple_test() -> impl Strategy<Value = Test> {
    prop_oneof![
        3 => var().prop_map(Test::Var),
        2 => constant().prop_map(Test::Const),
        2 => (relation(), prop_oneof![
            var().prop_map(Operand::Var),
            constant().prop_map(Operand::Const)
        ])
            .prop_map(|(r, o)| Test::Relation(r, o)),
        1 => prop::collection::vec(constant(), 0..3).prop_map(Test::Disjunction),
    ]
}

fn test() -> impl Strategy<Value = Test> {
    prop_oneof![
        4 => simple_test(),
        1 => prop::collection::vec(simple_test(), 1..4).prop_map(Test::Conjunction),
    ]
}

/// A test that may stand before a `.` in a path (a number there would read as a float).
fn path_step() -> impl Strategy<Value = Test> {
    prop_oneof![
        3 => "[a-z][a-z0-9-]{0,5}".prop_map(|s| Test::Const(Constant::Symbol(s))),
        1 => var().prop_map(Test::Var),
        1 => prop::collection::vec("[a-z]{1,4}".prop_map(Constant::Symbol), 1..3)
            .prop_map(Test::Disjunction),
    ]
}

fn attr_tests() -> impl Strategy<Value = AttrTests> {
    (
        any::<bool>(),
        prop::collection::vec(path_step(), 0..2),
        test(),
        prop::collection::vec((test(), any::<bool>()), 0..3),
    )
        .prop_map(|(negated, mut path, last, values)| {
            path.push(last);
            AttrTests {
                negated,
                path,
                values: values
                    .into_iter()
                    .map(|(test, acceptable)| ValueTest { test, acceptable })
                    .collect(),
                span: sp(),
            }
        })
}

fn id_conditions() -> impl Strategy<Value = IdConditions> {
    (
        prop_oneof![
            Just(GoalTest::None),
            Just(GoalTest::State),
            Just(GoalTest::Impasse)
        ],
        prop_oneof![4 => var().prop_map(Test::Var), 1 => test()],
        prop::collection::vec(attr_tests(), 0..4),
    )
        .prop_map(|(goal, id, attrs)| IdConditions {
            goal,
            id,
            attrs,
            span: sp(),
        })
}

fn condition() -> impl Strategy<Value = Condition> {
    let leaf = prop_oneof![
        4 => id_conditions().prop_map(Condition::Positive),
        1 => id_conditions().prop_map(Condition::Negative),
    ];
    leaf.prop_recursive(2, 8, 3, |inner| {
        prop_oneof![
            prop::collection::vec(inner.clone(), 1..3).prop_map(|conditions| Condition::Ncc {
                conditions,
                span: sp()
            }),
            prop::collection::vec(inner, 1..3).prop_map(|conditions| Condition::Group {
                conditions,
                span: sp()
            }),
        ]
    })
}

fn function_name() -> impl Strategy<Value = String> {
    prop_oneof![
        Just("+".to_string()),
        Just("-".to_string()),
        Just("*".to_string()),
        Just("write".to_string()),
        Just("crlf".to_string()),
        "[a-z][a-z-]{0,6}",
    ]
}

fn rhs_value() -> impl Strategy<Value = RhsValue> {
    let leaf = prop_oneof![
        2 => var().prop_map(RhsValue::Var),
        2 => constant().prop_map(RhsValue::Const),
    ];
    leaf.prop_recursive(2, 6, 3, |inner| {
        (function_name(), prop::collection::vec(inner, 0..3)).prop_map(|(name, args)| {
            RhsValue::Call(FunctionCall {
                name,
                args,
                span: sp(),
            })
        })
    })
}

fn rhs_path_step() -> impl Strategy<Value = RhsValue> {
    prop_oneof![
        3 => "[a-z][a-z0-9-]{0,5}".prop_map(|s| RhsValue::Const(Constant::Symbol(s))),
        1 => var().prop_map(RhsValue::Var),
    ]
}

fn pref() -> impl Strategy<Value = PrefSpec> {
    let unary = prop_oneof![
        Just(PrefKind::Acceptable),
        Just(PrefKind::Reject),
        Just(PrefKind::Require),
        Just(PrefKind::Prohibit),
        Just(PrefKind::Better),
        Just(PrefKind::Worse),
        Just(PrefKind::Indifferent),
        Just(PrefKind::Parallel),
    ]
    .prop_map(|kind| PrefSpec {
        kind,
        referent: None,
    });
    let binary = (
        prop_oneof![
            Just(PrefKind::Better),
            Just(PrefKind::Worse),
            Just(PrefKind::Indifferent),
            Just(PrefKind::Parallel),
        ],
        rhs_value(),
    )
        .prop_map(|(kind, r)| PrefSpec {
            kind,
            referent: Some(r),
        });
    prop_oneof![2 => unary, 1 => binary]
}

fn action() -> impl Strategy<Value = Action> {
    let make = (
        var(),
        prop::collection::vec(
            (
                prop::collection::vec(rhs_path_step(), 0..2),
                rhs_value(),
                prop::collection::vec((rhs_value(), prop::collection::vec(pref(), 0..3)), 1..3),
            ),
            0..3,
        ),
    )
        .prop_map(|(id, attrs)| {
            Action::Make(MakeAction {
                id: RhsValue::Var(id),
                attrs: attrs
                    .into_iter()
                    .map(|(mut path, last, values)| {
                        path.push(last);
                        AttrMake {
                            path,
                            values: values
                                .into_iter()
                                .map(|(value, prefs)| ValueMake { value, prefs })
                                .collect(),
                            span: sp(),
                        }
                    })
                    .collect(),
                span: sp(),
            })
        });
    let call =
        (function_name(), prop::collection::vec(rhs_value(), 0..3)).prop_map(|(name, args)| {
            Action::Call(FunctionCall {
                name,
                args,
                span: sp(),
            })
        });
    prop_oneof![3 => make, 1 => call]
}

fn flag() -> impl Strategy<Value = Flag> {
    prop_oneof![
        Just(Flag::OSupport),
        Just(Flag::ISupport),
        Just(Flag::Default),
        Just(Flag::Interrupt),
        Just(Flag::Chunk),
        Just(Flag::Template),
    ]
}

fn production() -> impl Strategy<Value = Production> {
    (
        prop_oneof![
            4 => "[a-z][a-z0-9*-]{1,10}".prop_filter("not an identifier", |n| {
                !(n.len() >= 2 && n[1..].bytes().all(|b| b.is_ascii_digit()))
            }),
            1 => "[a-z ]{1,6}",
        ],
        proptest::option::of("[ -~]{0,12}"),
        prop::collection::vec(flag(), 0..3),
        prop::collection::vec(condition(), 1..4),
        prop::collection::vec(action(), 0..4),
    )
        .prop_map(|(name, doc, flags, conditions, actions)| Production {
            name,
            name_span: sp(),
            doc,
            flags,
            conditions,
            actions,
            span: sp(),
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases()))]

    // Identifier-like symbols (`h01`) read back in Soar's normal form (`H1`); the printer
    // writes a symbol bare only when it reads back as itself, and quotes it otherwise.

    #[test]
    fn print_then_parse_gives_the_same_ast(p in production()) {
        let text = print::print_production(&p);
        let (items, diags) = parse_str(&text);
        prop_assert!(
            diags.iter().all(|d| !d.is_error()),
            "{text}\n{:?}",
            diags.iter().map(|d| (&d.code, &d.message)).collect::<Vec<_>>()
        );
        let expected = vec![Item::Production(p)];
        prop_assert_eq!(&items, &expected, "{}", text);
        // and printing what was read gives the same text
        prop_assert_eq!(print::print_items(&items), text);
    }

    #[test]
    fn the_fast_parser_and_the_grammar_agree(p in production()) {
        let text = print::print_production(&p);
        let body = &text[4..text.len() - 2];
        let (fast, fast_diags) = parse_body_with(body, BodyParser::Fast);
        let (pest, pest_diags) = parse_body_with(body, BodyParser::Pest);
        prop_assert!(fast.is_some(), "fast parser rejected\n{}", text);
        prop_assert_eq!(&fast, &pest, "{}", text);
        let codes = |d: &[cognicell::lang::Diagnostic]| d.iter().map(|d| d.code).collect::<Vec<_>>();
        prop_assert_eq!(codes(&fast_diags), codes(&pest_diags));
    }
}

#[test]
fn generated_productions_are_varied() {
    use proptest::strategy::ValueTree;
    use proptest::test_runner::TestRunner;
    let mut runner = TestRunner::deterministic();
    let mut text = String::new();
    for _ in 0..50 {
        let p = production().new_tree(&mut runner).expect("tree").current();
        text.push_str(&print::print_production(&p));
    }
    for needle in ["-{", "(state", "^", "<<", "|", "-->", " = ", " > ", "(+"] {
        assert!(
            text.contains(needle),
            "no `{needle}` in 50 generated productions"
        );
    }
}
