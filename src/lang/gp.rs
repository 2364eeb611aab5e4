//! `gp {...}` rule templates: every `[a b c]` value list is an alternative, and the template
//! stands for one production per combination, named `name*1`, `name*2`, ... in Soar's order
//! (the first list varies fastest). Expansion is textual, as in Soar, but keeps a map from
//! each generated offset back to the template so that diagnostics point into the file.

use super::ast::Span;
use super::diagnostic::Diagnostic;
use super::remap::Remap;

/// Most productions one template may stand for.
pub const MAX_EXPANSIONS: usize = 10_000;

/// A template that cannot be expanded.
#[derive(Clone, Debug)]
pub(crate) struct GpError {
    message: String,
    label: &'static str,
    help: &'static str,
    at: Span,
}

impl GpError {
    pub(crate) fn into_diagnostic(self, remap: &Remap) -> Diagnostic {
        Diagnostic::error("lang::gp", remap.span(self.at), self.message)
            .with_label(self.label)
            .with_help(self.help)
    }
}

enum Segment {
    Fixed(usize, usize),
    Alternatives(Vec<(usize, usize)>),
}

/// One expanded production text and its `(generated offset, template offset)` pieces.
pub(crate) type Expansion = (String, Vec<(usize, usize)>);

type OpenList = (usize, Vec<(usize, usize)>, Option<usize>);

fn segments(text: &str) -> Result<Vec<Segment>, GpError> {
    let b = text.as_bytes();
    let err = |at: usize, message: &str, label: &'static str, help: &'static str| GpError {
        message: message.to_string(),
        label,
        help,
        at: Span::new(at, (at + 1).min(text.len())),
    };
    let mut segs = Vec::new();
    let mut fixed_start = 0;
    let mut i = 0;
    // open list: where `[` stands, the values so far, where the current value started
    let mut list: Option<OpenList> = None;
    while i < b.len() {
        let c = b[i];
        match c {
            b'\\' => i += 2,
            b'|' => {
                let open = i;
                i += 1;
                while i < b.len() && b[i] != b'|' {
                    i += if b[i] == b'\\' { 2 } else { 1 };
                }
                if i >= b.len() {
                    return Err(err(
                        open,
                        "this `|` string is never closed",
                        "opened here",
                        "add the closing `|`",
                    ));
                }
                if let Some((_, _, word @ None)) = &mut list {
                    *word = Some(open);
                }
                i += 1;
            }
            b'#' if list.is_none() => {
                while i < b.len() && b[i] != b'\n' {
                    i += 1;
                }
            }
            b'[' => {
                if list.is_some() {
                    return Err(err(
                        i,
                        "`[` inside a `gp` value list",
                        "lists cannot nest",
                        "close the previous list with `]` first",
                    ));
                }
                if b.get(i + 1) == Some(&b']') {
                    return Err(err(
                        i,
                        "empty `gp` value list",
                        "`[]` has no values",
                        "put at least one value between the brackets",
                    ));
                }
                segs.push(Segment::Fixed(fixed_start, i));
                list = Some((i, Vec::new(), None));
                i += 1;
            }
            b']' => {
                let Some((_, mut values, word)) = list.take() else {
                    return Err(err(
                        i,
                        "`]` without `[`",
                        "closes no value list",
                        "remove it or add the `[` that opens the list",
                    ));
                };
                if let Some(w) = word {
                    values.push((w, i));
                }
                if b.get(i + 1) == Some(&b'[') {
                    return Err(err(
                        i + 1,
                        "`gp` value lists need a space between them",
                        "`][`",
                        "write `] [`",
                    ));
                }
                if values.is_empty() {
                    return Err(err(
                        i,
                        "empty `gp` value list",
                        "no values",
                        "put at least one value between the brackets",
                    ));
                }
                segs.push(Segment::Alternatives(values));
                i += 1;
                fixed_start = i;
            }
            c if c.is_ascii_whitespace() => {
                if let Some((_, values, word)) = &mut list
                    && let Some(w) = word.take()
                {
                    values.push((w, i));
                }
                i += 1;
            }
            _ => {
                if let Some((_, _, word @ None)) = &mut list {
                    *word = Some(i);
                }
                i += 1;
            }
        }
    }
    if let Some((open, _, _)) = list {
        return Err(err(
            open,
            "this `[` value list is never closed",
            "opened here",
            "add `]` after the last value",
        ));
    }
    segs.push(Segment::Fixed(fixed_start, b.len().min(text.len())));
    Ok(segs)
}

/// Expand a template body into one production body per combination of alternatives.
pub(crate) fn expand(text: &str) -> Result<Vec<Expansion>, GpError> {
    let segs = segments(text)?;
    let mut total: usize = 1;
    for s in &segs {
        if let Segment::Alternatives(v) = s {
            total = total.saturating_mul(v.len());
        }
    }
    if total > MAX_EXPANSIONS {
        return Err(GpError {
            message: format!(
                "this `gp` template stands for {total} productions (at most {MAX_EXPANSIONS})"
            ),
            label: "template",
            help: "split it into smaller templates",
            at: Span::new(0, 0),
        });
    }
    // end of the production name: first word of the body
    let lead = text.len() - text.trim_start().len();
    let name_end = text[lead..]
        .find(|c: char| c.is_whitespace())
        .map(|e| lead + e)
        .unwrap_or(text.len());
    let lists: Vec<&Vec<(usize, usize)>> = segs
        .iter()
        .filter_map(|s| match s {
            Segment::Alternatives(v) => Some(v),
            Segment::Fixed(..) => None,
        })
        .collect();
    let mut counters = vec![0usize; lists.len()];
    let mut all = Vec::with_capacity(total);
    for n in 1..=total {
        let mut out = String::with_capacity(text.len() + 8);
        let mut pieces = Vec::new();
        let mut list_index = 0;
        let mut inserted = false;
        let mut push = |out: &mut String, pieces: &mut Vec<(usize, usize)>, s: usize, e: usize| {
            if s >= e {
                return;
            }
            if !inserted && s <= name_end && name_end <= e {
                inserted = true;
                pieces.push((out.len(), s));
                out.push_str(&text[s..name_end]);
                pieces.push((out.len(), name_end));
                out.push_str(&format!("*{n}"));
                pieces.push((out.len(), name_end));
                out.push_str(&text[name_end..e]);
            } else {
                pieces.push((out.len(), s));
                out.push_str(&text[s..e]);
            }
        };
        for s in &segs {
            match s {
                Segment::Fixed(a, b) => push(&mut out, &mut pieces, *a, *b),
                Segment::Alternatives(v) => {
                    let (a, b) = v[counters[list_index]];
                    push(&mut out, &mut pieces, a, b);
                    list_index += 1;
                }
            }
        }
        all.push((out, pieces));
        // advance: the first list varies fastest
        for (k, c) in counters.iter_mut().enumerate() {
            *c += 1;
            if *c < lists[k].len() {
                break;
            }
            *c = 0;
        }
    }
    Ok(all)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn texts(t: &str) -> Vec<String> {
        expand(t).unwrap().into_iter().map(|e| e.0).collect()
    }

    #[test]
    fn expands_in_soar_order_with_numbered_names() {
        assert_eq!(
            texts("r (state <s> ^a [x y]) --> (<s> ^b [1 |two words|])"),
            vec![
                "r*1 (state <s> ^a x) --> (<s> ^b 1)",
                "r*2 (state <s> ^a y) --> (<s> ^b 1)",
                "r*3 (state <s> ^a x) --> (<s> ^b |two words|)",
                "r*4 (state <s> ^a y) --> (<s> ^b |two words|)",
            ]
        );
    }

    #[test]
    fn without_lists_it_is_one_production() {
        assert_eq!(texts("r (state <s>) -->"), vec!["r*1 (state <s>) -->"]);
    }

    #[test]
    fn bad_templates_are_errors() {
        assert!(expand("r (state <s> ^a []) -->").is_err());
        assert!(expand("r (state <s> ^a [x) -->").is_err());
        assert!(expand("r (state <s> ^a x]) -->").is_err());
        assert!(expand("r (state <s> ^a [x][y]) -->").is_err());
        assert_eq!(texts("r (state <s> ^a |[x]|) -->").len(), 1);
    }

    #[test]
    fn positions_map_back_to_the_template() {
        let t = "r (state <s> ^a [x y]) -->";
        let (g, pieces) = &expand(t).unwrap()[1];
        let remap = Remap::from_pieces(pieces.clone());
        let at = g.find('y').unwrap();
        assert_eq!(remap.map(at), t.find('y').unwrap());
        assert_eq!(
            remap.map(g.find("(state").unwrap()),
            t.find("(state").unwrap()
        );
    }
}
