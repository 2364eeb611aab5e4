//! A hand-written parser for well-formed production bodies: the same language as
//! `grammar/soar.pest`, rule for rule (each function is named after its grammar rule and
//! follows its PEG semantics: ordered choice without backtracking into a committed
//! alternative, white space only where pest allows it), but about ten times faster.
//!
//! It answers "this body is well formed, here is its AST" or "no". On "no" the caller
//! parses the body again with pest, which is the authority on the language and produces
//! the diagnostic. A differential test (`tests/lang_differential.rs`) checks that both
//! parsers accept the same bodies and build the same ASTs.

use super::ast::*;
use super::diagnostic::Diagnostic;
use super::parser::{
    check_name, flag_value, float_value, int_value, pref_kind, relation_of, symbol_value, unescape,
    var_name,
};
use super::prescan::is_constituent;
use super::remap::Remap;

/// Parse a production body; `None` when it is not well formed (pest will say why).
pub(crate) fn parse(
    text: &str,
    remap: &Remap,
    whole: Span,
    diags: &mut Vec<Diagnostic>,
) -> Option<Production> {
    let mut p = P {
        t: text,
        b: text.as_bytes(),
        i: 0,
        remap,
        diags: Vec::new(),
    };
    let prod = p.production_body(whole)?;
    diags.append(&mut p.diags);
    Some(prod)
}

struct P<'a> {
    t: &'a str,
    b: &'a [u8],
    i: usize,
    remap: &'a Remap,
    diags: Vec<Diagnostic>,
}

fn is_ws(c: u8) -> bool {
    c == b' ' || (b'\t'..=b'\r').contains(&c) || c == b';'
}

fn is_special_start(c: u8) -> bool {
    (b'<'..=b'>').contains(&c) || matches!(c, b'-' | b'+' | b'&' | b'@')
}

const SPECIAL: [&[u8]; 14] = [
    b"-->", b"<=>", b"<<", b">>", b"<>", b"<=", b">=", b"<", b">", b"=", b"+", b"-", b"&", b"@",
];
const RELATIONS: [&[u8]; 7] = [b"<=>", b"<>", b"<=", b">=", b"<", b">", b"="];

impl<'a> P<'a> {
    fn span(&self, s: usize, e: usize) -> Span {
        self.remap.span(Span::new(s, e))
    }

    fn at(&self, k: usize) -> Option<u8> {
        self.b.get(k).copied()
    }

    /// pest's implicit `(WHITESPACE | COMMENT)*`.
    fn ws(&mut self) {
        while let Some(c) = self.at(self.i) {
            if is_ws(c) {
                self.i += 1;
            } else if c == b'#' {
                while self.at(self.i).is_some_and(|c| c != b'\n') {
                    self.i += 1;
                }
            } else {
                break;
            }
        }
    }

    fn boundary(&self, k: usize) -> bool {
        !self.at(k).is_some_and(is_constituent)
    }

    fn starts(&self, k: usize, lit: &[u8]) -> bool {
        self.b.get(k..k + lit.len()) == Some(lit)
    }

    /// `lit ~ boundary` at the cursor; consumes it when it matches.
    fn word(&mut self, lit: &[u8]) -> bool {
        if self.starts(self.i, lit) && self.boundary(self.i + lit.len()) {
            self.i += lit.len();
            true
        } else {
            false
        }
    }

    fn byte(&mut self, c: u8) -> bool {
        if self.at(self.i) == Some(c) {
            self.i += 1;
            true
        } else {
            false
        }
    }

    fn constituents(&self, mut k: usize) -> usize {
        while self.at(k).is_some_and(is_constituent) {
            k += 1;
        }
        k
    }

    /// First literal of an ordered choice that matches at `k`, then `boundary`.
    fn choice_then_boundary(&self, k: usize, lits: &[&[u8]]) -> Option<usize> {
        let lit = lits.iter().find(|l| self.starts(k, l))?;
        self.boundary(k + lit.len()).then_some(k + lit.len())
    }

    // ------------------------------------------------------------ tokens

    fn variable_end(&self, k: usize) -> Option<usize> {
        if self.at(k) != Some(b'<') {
            return None;
        }
        if self.starts(k + 1, b"=>") && self.boundary(k + 3) {
            return None;
        }
        let mut j = k + 1;
        let mut n = 0;
        loop {
            if self.at(j) == Some(b'>') && self.boundary(j + 1) {
                break;
            }
            if self.at(j).is_some_and(is_constituent) {
                j += 1;
                n += 1;
            } else {
                break;
            }
        }
        (n > 0 && self.at(j) == Some(b'>') && self.boundary(j + 1)).then_some(j + 1)
    }

    fn digits(&self, mut k: usize) -> usize {
        while self.at(k).is_some_and(|c| c.is_ascii_digit()) {
            k += 1;
        }
        k
    }

    fn float_end(&self, k: usize) -> Option<usize> {
        let mut j = k;
        if matches!(self.at(j), Some(b'+' | b'-')) {
            j += 1;
        }
        let d = if self.at(j) == Some(b'.') { j + 1 } else { j };
        if !self.at(d).is_some_and(|c| c.is_ascii_digit()) {
            return None;
        }
        j = self.digits(j);
        if self.at(j) != Some(b'.') {
            return None;
        }
        j = self.digits(j + 1);
        if matches!(self.at(j), Some(b'e' | b'E')) {
            let mut e = j + 1;
            if matches!(self.at(e), Some(b'+' | b'-')) {
                e += 1;
            }
            let ed = self.digits(e);
            if ed > e {
                j = ed;
            }
        }
        self.boundary(j).then_some(j)
    }

    fn int_end(&self, k: usize) -> Option<usize> {
        let mut j = k;
        if matches!(self.at(j), Some(b'+' | b'-')) {
            j += 1;
        }
        let d = self.digits(j);
        (d > j && self.boundary(d)).then_some(d)
    }

    fn sym_end(&self, k: usize) -> Option<usize> {
        let c = self.at(k)?;
        if is_special_start(c) && self.choice_then_boundary(k, &SPECIAL).is_some() {
            return None;
        }
        let e = self.constituents(k);
        (e > k).then_some(e)
    }

    /// `|...|` or `"..."` with backslash escapes: the end and the inner range.
    fn quoted_end(&self, k: usize, q: u8) -> Option<(usize, usize, usize)> {
        if self.at(k) != Some(q) {
            return None;
        }
        let mut j = k + 1;
        loop {
            match self.at(j) {
                None => return None,
                Some(c) if c == q => return Some((j + 1, k + 1, j)),
                Some(b'\\') if j + 1 < self.b.len() => {
                    j += 1;
                    j += self.t[j..].chars().next().map(char::len_utf8).unwrap_or(1);
                }
                Some(_) => j += self.t[j..].chars().next().map(char::len_utf8).unwrap_or(1),
            }
        }
    }

    fn constant(&mut self) -> Option<Constant> {
        let k = self.i;
        if let Some(e) = self.float_end(k) {
            self.i = e;
            return Some(float_value(&self.t[k..e], self.span(k, e), &mut self.diags));
        }
        if let Some(e) = self.int_end(k) {
            self.i = e;
            return Some(int_value(&self.t[k..e], self.span(k, e), &mut self.diags));
        }
        if let Some((e, s0, s1)) = self.quoted_end(k, b'|') {
            self.i = e;
            return Some(Constant::Symbol(unescape(&self.t[s0..s1])));
        }
        let e = self.sym_end(k)?;
        self.i = e;
        Some(symbol_value(
            &self.t[k..e],
            self.span(k, e),
            &mut self.diags,
        ))
    }

    // ------------------------------------------------------------ production

    fn production_body(&mut self, whole: Span) -> Option<Production> {
        self.ws();
        let name_start = self.i;
        let name = if let Some((e, s0, s1)) = self.quoted_end(self.i, b'|') {
            self.i = e;
            unescape(&self.t[s0..s1])
        } else {
            let e = self.constituents(self.i);
            if e == self.i {
                return None;
            }
            self.i = e;
            let n = self.t[name_start..e].to_string();
            check_name(&n, self.span(name_start, e), &mut self.diags);
            n
        };
        let name_span = self.span(name_start, self.i);
        self.ws();
        let mut doc = None;
        if let Some((e, s0, s1)) = self.quoted_end(self.i, b'"') {
            doc = Some(unescape(&self.t[s0..s1]));
            self.i = e;
            self.ws();
        }
        let mut flags = Vec::new();
        while self.at(self.i) == Some(b':') && self.at(self.i + 1).is_some_and(is_constituent) {
            let s = self.i;
            let e = self.constituents(s + 1);
            self.i = e;
            if let Some(f) = flag_value(&self.t[s..e], self.span(s, e), &mut self.diags) {
                flags.push(f);
            }
            self.ws();
        }
        let conditions = self.cond_plus()?;
        self.ws();
        if !self.word(b"-->") {
            return None;
        }
        self.ws();
        let mut actions = Vec::new();
        while let Some(a) = self.rhs_action() {
            actions.push(a);
            self.ws();
        }
        self.ws();
        if self.i != self.b.len() {
            return None;
        }
        Some(Production {
            name,
            name_span,
            doc,
            flags,
            conditions,
            actions,
            span: whole,
        })
    }

    // ------------------------------------------------------------ conditions

    /// `cond+` with white space between.
    fn cond_plus(&mut self) -> Option<Vec<Condition>> {
        let mut out = vec![self.cond()?];
        loop {
            let save = self.i;
            self.ws();
            match self.cond() {
                Some(c) => out.push(c),
                None => {
                    self.i = save;
                    return Some(out);
                }
            }
        }
    }

    fn cond(&mut self) -> Option<Condition> {
        let start = self.i;
        match self.at(start)? {
            b'-' => {
                if !self.word(b"-") {
                    return None;
                }
                self.ws();
                match self.at(self.i) {
                    Some(b'{') => {
                        self.i += 1;
                        self.ws();
                        let conditions = self.cond_plus();
                        let conditions = match conditions {
                            Some(c) => c,
                            None => {
                                self.i = start;
                                return None;
                            }
                        };
                        self.ws();
                        if !self.byte(b'}') {
                            self.i = start;
                            return None;
                        }
                        Some(Condition::Ncc {
                            conditions,
                            span: self.span(start, self.i),
                        })
                    }
                    Some(b'(') => match self.conds_for_one_id() {
                        Some(mut ids) => {
                            ids.span = self.span(start, self.i);
                            Some(Condition::Negative(ids))
                        }
                        None => {
                            self.i = start;
                            None
                        }
                    },
                    _ => {
                        self.i = start;
                        None
                    }
                }
            }
            b'{' => {
                self.i += 1;
                self.ws();
                let Some(conditions) = self.cond_plus() else {
                    self.i = start;
                    return None;
                };
                self.ws();
                if !self.byte(b'}') {
                    self.i = start;
                    return None;
                }
                Some(Condition::Group {
                    conditions,
                    span: self.span(start, self.i),
                })
            }
            b'(' => {
                let r = self.conds_for_one_id().map(Condition::Positive);
                if r.is_none() {
                    self.i = start;
                }
                r
            }
            _ => None,
        }
    }

    fn conds_for_one_id(&mut self) -> Option<IdConditions> {
        let start = self.i;
        if !self.byte(b'(') {
            return None;
        }
        self.ws();
        let mut goal = GoalTest::None;
        if self.word(b"state") {
            goal = GoalTest::State;
            self.ws();
        } else if self.word(b"impasse") {
            goal = GoalTest::Impasse;
            self.ws();
        }
        let id = self.test()?;
        let mut attrs = Vec::new();
        loop {
            let save = self.i;
            self.ws();
            match self.attr_value_tests() {
                Some(a) => attrs.push(a),
                None => {
                    self.i = save;
                    break;
                }
            }
        }
        self.ws();
        if !self.byte(b')') {
            return None;
        }
        Some(IdConditions {
            goal,
            id,
            attrs,
            span: self.span(start, self.i),
        })
    }

    fn attr_value_tests(&mut self) -> Option<AttrTests> {
        let start = self.i;
        let mut negated = false;
        if self.word(b"-") {
            negated = true;
            self.ws();
        }
        if !self.byte(b'^') {
            self.i = start;
            return None;
        }
        self.ws();
        let Some(path) = self.attr_path() else {
            self.i = start;
            return None;
        };
        let mut end = self.i;
        let mut values = Vec::new();
        loop {
            let save = self.i;
            self.ws();
            match self.value_test() {
                Some(v) => {
                    values.push(v);
                    end = self.i;
                }
                None => {
                    self.i = save;
                    break;
                }
            }
        }
        Some(AttrTests {
            negated,
            path,
            values,
            span: self.span(start, end),
        })
    }

    /// Atomic: no white space before a `.`, any after it.
    fn attr_path(&mut self) -> Option<Vec<Test>> {
        let mut path = vec![self.test()?];
        while self.at(self.i) == Some(b'.') {
            let save = self.i;
            self.i += 1;
            self.ws();
            match self.test() {
                Some(t) => path.push(t),
                None => {
                    self.i = save;
                    break;
                }
            }
        }
        Some(path)
    }

    fn value_test(&mut self) -> Option<ValueTest> {
        let test = self.test()?;
        let save = self.i;
        self.ws();
        let acceptable = self.word(b"+");
        if !acceptable {
            self.i = save;
        }
        Some(ValueTest { test, acceptable })
    }

    fn test(&mut self) -> Option<Test> {
        if self.at(self.i) == Some(b'{') {
            let start = self.i;
            self.i += 1;
            self.ws();
            let mut ts = vec![match self.simple_test() {
                Some(t) => t,
                None => {
                    self.i = start;
                    return None;
                }
            }];
            loop {
                let save = self.i;
                self.ws();
                match self.simple_test() {
                    Some(t) => ts.push(t),
                    None => {
                        self.i = save;
                        break;
                    }
                }
            }
            self.ws();
            if !self.byte(b'}') {
                self.i = start;
                return None;
            }
            return Some(Test::Conjunction(ts));
        }
        self.simple_test()
    }

    fn simple_test(&mut self) -> Option<Test> {
        let start = self.i;
        if self.word(b"<<") {
            let mut cs = Vec::new();
            loop {
                let save = self.i;
                self.ws();
                match self.constant() {
                    Some(c) => cs.push(c),
                    None => {
                        self.i = save;
                        break;
                    }
                }
            }
            self.ws();
            if !self.word(b">>") {
                self.i = start;
                return None;
            }
            return Some(Test::Disjunction(cs));
        }
        // relational_test = relation? ~ single_test
        let mut relation = None;
        if let Some(e) = self.choice_then_boundary(self.i, &RELATIONS) {
            relation = Some(relation_of(&self.t[self.i..e]));
            self.i = e;
            self.ws();
        }
        let operand = if let Some(e) = self.variable_end(self.i) {
            let v = var_name(&self.t[self.i..e]);
            self.i = e;
            Operand::Var(v)
        } else {
            match self.constant() {
                Some(c) => Operand::Const(c),
                None => {
                    self.i = start;
                    return None;
                }
            }
        };
        Some(match (relation, operand) {
            (None, Operand::Var(v)) => Test::Var(v),
            (None, Operand::Const(c)) => Test::Const(c),
            (Some(r), o) => Test::Relation(r, o),
        })
    }

    // ------------------------------------------------------------ actions

    fn rhs_action(&mut self) -> Option<Action> {
        let start = self.i;
        if !self.byte(b'(') {
            return None;
        }
        self.ws();
        let action = if let Some(e) = self.variable_end(self.i) {
            let id = RhsValue::Var(var_name(&self.t[self.i..e]));
            self.i = e;
            let mut attrs = Vec::new();
            loop {
                let save = self.i;
                self.ws();
                match self.attr_value_make() {
                    Some(a) => attrs.push(a),
                    None => {
                        self.i = save;
                        break;
                    }
                }
            }
            self.ws();
            if !self.byte(b')') {
                self.i = start;
                return None;
            }
            Action::Make(MakeAction {
                id,
                attrs,
                span: self.span(start, self.i),
            })
        } else {
            let Some((name, args)) = self.function_call_body() else {
                self.i = start;
                return None;
            };
            self.ws();
            if !self.byte(b')') {
                self.i = start;
                return None;
            }
            Action::Call(FunctionCall {
                name,
                args,
                span: self.span(start, self.i),
            })
        };
        Some(action)
    }

    fn attr_value_make(&mut self) -> Option<AttrMake> {
        let start = self.i;
        if !self.byte(b'^') {
            return None;
        }
        self.ws();
        let Some(path) = self.rhs_attr_path() else {
            self.i = start;
            return None;
        };
        self.ws();
        let mut values = vec![match self.value_make() {
            Some(v) => v,
            None => {
                self.i = start;
                return None;
            }
        }];
        let mut end = self.i;
        loop {
            let save = self.i;
            self.ws();
            match self.value_make() {
                Some(v) => {
                    values.push(v);
                    end = self.i;
                }
                None => {
                    self.i = save;
                    break;
                }
            }
        }
        Some(AttrMake {
            path,
            values,
            span: self.span(start, end),
        })
    }

    fn rhs_attr_path(&mut self) -> Option<Vec<RhsValue>> {
        let mut path = vec![self.rhs_value()?];
        while self.at(self.i) == Some(b'.') {
            let save = self.i;
            self.i += 1;
            self.ws();
            match self.rhs_value() {
                Some(v) => path.push(v),
                None => {
                    self.i = save;
                    break;
                }
            }
        }
        Some(path)
    }

    fn value_make(&mut self) -> Option<ValueMake> {
        let value = self.rhs_value()?;
        let save = self.i;
        self.ws();
        if !self.byte(b',') {
            self.i = save;
        }
        let mut prefs = Vec::new();
        loop {
            let save = self.i;
            self.ws();
            match self.preference_specifier() {
                Some(p) => prefs.push(p),
                None => {
                    self.i = save;
                    break;
                }
            }
        }
        Some(ValueMake { value, prefs })
    }

    fn unary_pref_op_end(&self, k: usize) -> Option<usize> {
        match self.at(k)? {
            b'+' | b'-' if self.boundary(k + 1) => Some(k + 1),
            b'!' | b'~' => Some(k + 1),
            _ => None,
        }
    }

    fn binary_pref_op_end(&self, k: usize) -> Option<usize> {
        match self.at(k)? {
            b'>' | b'=' | b'<' | b'&' if self.boundary(k + 1) => Some(k + 1),
            _ => None,
        }
    }

    /// An optional `,` after white space (consumed only when present).
    fn optional_comma(&mut self) {
        let save = self.i;
        self.ws();
        if !self.byte(b',') {
            self.i = save;
        }
    }

    fn preference_specifier(&mut self) -> Option<PrefSpec> {
        let start = self.i;
        if let Some(e) = self.binary_pref_op_end(start) {
            let kind = pref_kind(&self.t[start..e]);
            // binary_preference: op ~ !("," | ")" | "^" | pref_op_start) ~ rhs_value ~ comma?
            self.i = e;
            self.ws();
            let k = self.i;
            let blocked = matches!(self.at(k), Some(b',' | b')' | b'^'))
                || self.unary_pref_op_end(k).is_some()
                || self.binary_pref_op_end(k).is_some();
            if !blocked && let Some(r) = self.rhs_value() {
                self.optional_comma();
                return Some(PrefSpec {
                    kind,
                    referent: Some(r),
                });
            }
            // forced_unary_preference: op ~ comma?
            self.i = e;
            self.optional_comma();
            return Some(PrefSpec {
                kind,
                referent: None,
            });
        }
        let e = self.unary_pref_op_end(start)?;
        self.i = e;
        self.optional_comma();
        Some(PrefSpec {
            kind: pref_kind(&self.t[start..e]),
            referent: None,
        })
    }

    fn rhs_value(&mut self) -> Option<RhsValue> {
        let start = self.i;
        if self.at(start) == Some(b'(') {
            self.i += 1;
            self.ws();
            let Some((name, args)) = self.function_call_body() else {
                self.i = start;
                return None;
            };
            self.ws();
            if !self.byte(b')') {
                self.i = start;
                return None;
            }
            return Some(RhsValue::Call(FunctionCall {
                name,
                args,
                span: self.span(start, self.i),
            }));
        }
        if let Some(e) = self.variable_end(start) {
            self.i = e;
            return Some(RhsValue::Var(var_name(&self.t[start..e])));
        }
        self.constant().map(RhsValue::Const)
    }

    fn function_call_body(&mut self) -> Option<(String, Vec<RhsValue>)> {
        let k = self.i;
        let e = if self.word(b"+") || self.word(b"-") {
            self.i
        } else {
            self.sym_end(k)?
        };
        self.i = e;
        let name = self.t[k..e].to_string();
        let mut args = Vec::new();
        loop {
            let save = self.i;
            self.ws();
            match self.rhs_value() {
                Some(v) => args.push(v),
                None => {
                    self.i = save;
                    break;
                }
            }
        }
        Some((name, args))
    }
}
