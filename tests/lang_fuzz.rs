//! Whatever the bytes, the rule language never panics: random bytes, and real agent rules
//! with tokens deleted, duplicated or swapped, go through parse, load and check; every
//! problem must come back as a diagnostic with a span inside the text. For the mutated
//! productions the fast parser and the pest grammar must also agree.
//!
//! `PROPTEST_CASES` sets the cases per test (default 5,000; two tests, so 10,000 in all).

use cognicell::lang::{BodyParser, check, load, parse_body_with, parse_str};
use proptest::prelude::*;
use std::path::Path;
use std::sync::OnceLock;

const AGENTS: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../shared/soar-agents");

fn cases() -> u32 {
    std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(5000)
}

/// Top-level chunks (one production or command each) of the agent files, or a small built-in
/// corpus when the shared folder is absent.
fn corpus() -> &'static Vec<String> {
    static CORPUS: OnceLock<Vec<String>> = OnceLock::new();
    CORPUS.get_or_init(|| {
        let mut chunks = Vec::new();
        let mut files = Vec::new();
        collect(Path::new(AGENTS), &mut files);
        if files.is_empty() {
            eprintln!("note: {AGENTS} is absent; mutating the built-in corpus only");
        }
        for f in files {
            let Ok(text) = std::fs::read_to_string(&f) else {
                continue;
            };
            let mut cur = String::new();
            for line in text.lines() {
                if (line.starts_with("sp ") || line.starts_with("gp ")) && !cur.trim().is_empty() {
                    chunks.push(std::mem::take(&mut cur));
                }
                cur.push_str(line);
                cur.push('\n');
            }
            if !cur.trim().is_empty() {
                chunks.push(cur);
            }
        }
        chunks.push("sp {a\n  (state <s> ^operator <o> + ^x { <> 3 <y> } -^z)\n  -{ (<s> ^q <q>) (<q> ^r << a b >>) }\n-->\n  (<s> ^operator <o> = 0.5, > ^v (+ <y> 1) -)\n  (write (crlf) |x|)}\n".into());
        chunks.push("gp {g (state <s> ^a [x y |z w|]) --> (<s> ^b [1 2])}\nsrand 3\nwatch 0\n".into());
        chunks
    })
}

fn collect(dir: &Path, out: &mut Vec<std::path::PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    let mut paths: Vec<_> = entries.filter_map(|e| e.ok()).map(|e| e.path()).collect();
    paths.sort();
    for p in paths {
        if p.is_dir() {
            collect(&p, out);
        } else if p.extension().is_some_and(|e| e == "soar") {
            out.push(p);
        }
    }
}

/// Split into tokens that keep their text: runs of word characters, single punctuation,
/// and runs of blanks.
fn tokens(text: &str) -> Vec<&str> {
    let mut out = Vec::new();
    let mut start = 0;
    let kind = |c: char| {
        if c.is_whitespace() {
            0
        } else if c.is_alphanumeric() || "$%&*+-/:<=>?_@".contains(c) {
            1
        } else {
            2
        }
    };
    let mut prev: Option<u8> = None;
    for (i, c) in text.char_indices() {
        let k = kind(c);
        if prev.is_some_and(|p| p != k || k == 2) && i > start {
            out.push(&text[start..i]);
            start = i;
        }
        prev = Some(k);
    }
    if start < text.len() {
        out.push(&text[start..]);
    }
    out
}

#[derive(Clone, Debug)]
enum Mutation {
    Delete(usize),
    Duplicate(usize),
    Swap(usize, usize),
    Insert(usize, &'static str),
}

fn mutate(text: &str, muts: &[Mutation]) -> String {
    let mut t: Vec<&str> = tokens(text);
    for m in muts {
        if t.is_empty() {
            break;
        }
        let n = t.len();
        match *m {
            Mutation::Delete(i) => {
                t.remove(i % n);
            }
            Mutation::Duplicate(i) => {
                let x = t[i % n];
                t.insert(i % n, x);
            }
            Mutation::Swap(i, j) => t.swap(i % n, j % n),
            Mutation::Insert(i, s) => t.insert(i % n, s),
        }
    }
    t.concat()
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        3 => any::<usize>().prop_map(Mutation::Delete),
        2 => any::<usize>().prop_map(Mutation::Duplicate),
        2 => (any::<usize>(), any::<usize>()).prop_map(|(i, j)| Mutation::Swap(i, j)),
        1 => (any::<usize>(), prop::sample::select(vec![
            "(", ")", "{", "}", "^", "-->", "<", ">", "|", "\"", "#", "\n", "-", "+", ".", "sp {", "[", "\u{1a}", "é",
        ])).prop_map(|(i, s)| Mutation::Insert(i, s)),
    ]
}

/// Parse, load and check; every diagnostic must point inside the text.
fn no_panic_and_spans_inside(text: &str) {
    let (_, diags) = parse_str(text);
    for d in &diags {
        assert!(
            d.span.start <= d.span.end && d.span.end <= text.len(),
            "span {:?} outside {} bytes: {}",
            d.span,
            text.len(),
            d.message
        );
    }
    let loaded = load::load_str("fuzz.soar", text, &load::LoadOptions::default());
    let more = check::check(&loaded);
    for d in loaded.diagnostics.iter().chain(&more) {
        let rendered = d.render(&loaded.sources, false);
        assert!(!rendered.is_empty());
    }
}

/// The body of the first `sp {...}` in a chunk (roughly: first `{` to last `}`).
fn body_of(text: &str) -> Option<&str> {
    let s = text.find("sp {")? + 4;
    let e = text.rfind('}')?;
    (e > s).then(|| &text[s..e])
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases()))]

    #[test]
    fn random_bytes_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..400)) {
        let text = String::from_utf8_lossy(&bytes);
        no_panic_and_spans_inside(&text);
        let with_sp = format!("sp {{{text}}}");
        no_panic_and_spans_inside(&with_sp);
    }

    #[test]
    fn mutated_agent_rules_never_panic_and_both_parsers_agree(
        pick in any::<prop::sample::Index>(),
        count in 1usize..3,
        muts in prop::collection::vec(mutation(), 1..5),
    ) {
        let corpus = corpus();
        let start = pick.index(corpus.len());
        let end = (start + count).min(corpus.len());
        let original = corpus[start..end].concat();
        let text = mutate(&original, &muts);
        no_panic_and_spans_inside(&text);
        if let Some(body) = body_of(&text) {
            let (fast, _) = parse_body_with(body, BodyParser::Fast);
            let (pest, _) = parse_body_with(body, BodyParser::Pest);
            prop_assert_eq!(fast, pest, "{}", body);
        }
    }
}

#[test]
fn deep_nesting_is_an_error_not_a_crash() {
    for open in ["(", "{", "-{", "(+ "] {
        let text = format!("sp {{a (state <s>) --> {}}}", open.repeat(100_000));
        let (_, diags) = parse_str(&text);
        assert!(!diags.is_empty());
        let text = format!(
            "sp {{a {} --> }}",
            open.repeat(60) + "(state <s>)" + &")".repeat(60)
        );
        let _ = parse_str(&text);
    }
}
