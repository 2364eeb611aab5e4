//! Interned symbols: string constants, integers, floats and identifiers such as `S1`.
//!
//! A [`Symbol`] is a small `Copy` value; strings and identifiers are indices into the
//! [`Symbols`] table, so equality and hashing never touch text. Integers and floats are
//! stored inline. As in Soar, `1` and `1.0` are different symbols for equality tests, while
//! relational tests (`<`, `>=`, ...) compare numbers across the two kinds.

use std::cmp::Ordering;
use std::collections::HashMap;
use std::fmt;

/// One symbol of working memory.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Symbol {
    /// An identifier (`S1`, `O12`): index into the identifier table.
    Id(u32),
    /// A string constant: index into the string table.
    Str(u32),
    /// An integer constant.
    Int(i64),
    /// A float constant, stored as its bit pattern so that it can be hashed.
    Float(FloatBits),
}

/// An `f64` stored by bit pattern (hashable, totally ordered by bits for maps only).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct FloatBits(pub u64);

impl FloatBits {
    /// The float value.
    pub fn get(self) -> f64 {
        f64::from_bits(self.0)
    }
}

impl Symbol {
    /// A float symbol.
    pub fn float(x: f64) -> Symbol {
        // Normalise -0.0 to 0.0 so that the two compare equal as symbols.
        let x = if x == 0.0 { 0.0 } else { x };
        Symbol::Float(FloatBits(x.to_bits()))
    }

    /// Whether this is an identifier.
    pub fn is_id(self) -> bool {
        matches!(self, Symbol::Id(_))
    }

    /// The numeric value of an integer or float symbol.
    pub fn as_f64(self) -> Option<f64> {
        match self {
            Symbol::Int(i) => Some(i as f64),
            Symbol::Float(f) => Some(f.get()),
            _ => None,
        }
    }

    /// The kind of symbol, for Soar's `<=>` (same type) test.
    pub fn kind(self) -> SymbolKind {
        match self {
            Symbol::Id(_) => SymbolKind::Id,
            Symbol::Str(_) => SymbolKind::Str,
            Symbol::Int(_) => SymbolKind::Int,
            Symbol::Float(_) => SymbolKind::Float,
        }
    }
}

/// The four kinds of symbol.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum SymbolKind {
    /// Identifier.
    Id,
    /// String constant.
    Str,
    /// Integer.
    Int,
    /// Float.
    Float,
}

/// What the table knows of one identifier.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct IdInfo {
    /// The letter Soar names it by (`S` for states, `O` for operators, ...).
    pub letter: char,
    /// Its number within that letter.
    pub number: u64,
    /// Whether it is a state (a goal): `(state <s> ...)` conditions test this.
    pub goal: bool,
    /// Whether it is an impasse: `(impasse <i> ...)` conditions test this.
    pub impasse: bool,
}

/// The symbol table: interned strings and identifiers with Soar's naming counters.
#[derive(Clone, Debug, Default)]
pub struct Symbols {
    strings: Vec<String>,
    string_index: HashMap<String, u32>,
    /// Per identifier, packed into 8 bytes (an identifier is made per operator, so a long
    /// run makes millions): number << 8 | letter index << 2 | impasse << 1 | goal.
    ids: Vec<u64>,
    counters: [u64; 26],
    /// Table entries of identifiers that are gone, for reuse (names are never reused).
    free_ids: Vec<u32>,
}

impl Symbols {
    /// An empty table.
    pub fn new() -> Symbols {
        Symbols::default()
    }

    /// The string symbol for `text`, interning it on first use.
    pub fn str(&mut self, text: &str) -> Symbol {
        if let Some(&i) = self.string_index.get(text) {
            return Symbol::Str(i);
        }
        let i = self.strings.len() as u32;
        self.strings.push(text.to_owned());
        self.string_index.insert(text.to_owned(), i);
        Symbol::Str(i)
    }

    /// The string symbol for `text` if it was ever interned.
    pub fn find_str(&self, text: &str) -> Option<Symbol> {
        self.string_index.get(text).map(|&i| Symbol::Str(i))
    }

    /// The text of a string symbol.
    pub fn text(&self, i: u32) -> &str {
        &self.strings[i as usize]
    }

    /// A new identifier named by `letter` (upper-cased; non-letters become `I`), numbered
    /// by a counter per letter as Soar does.
    pub fn new_id(&mut self, letter: char) -> Symbol {
        let letter = id_letter(letter);
        let slot = (letter as u8 - b'A') as usize;
        self.counters[slot] += 1;
        let packed = (self.counters[slot] << 8) | ((slot as u64) << 2);
        if let Some(i) = self.free_ids.pop() {
            self.ids[i as usize] = packed;
            return Symbol::Id(i);
        }
        let i = self.ids.len() as u32;
        self.ids.push(packed);
        Symbol::Id(i)
    }

    /// Give back the table entry of an identifier nothing refers to any more: a later
    /// [`Symbols::new_id`] reuses it under a new name (Soar frees its symbols the same way;
    /// only the name counters keep growing). The caller guarantees that no `Symbol` for it
    /// is held anywhere.
    pub fn release_id(&mut self, id: Symbol) {
        if let Symbol::Id(i) = id {
            debug_assert!(!self.free_ids.contains(&i), "identifier released twice");
            self.free_ids.push(i);
        }
    }

    /// Information on an identifier.
    pub fn id_info(&self, i: u32) -> IdInfo {
        let x = self.ids[i as usize];
        IdInfo {
            letter: (b'A' + ((x >> 2) & 31) as u8) as char,
            number: x >> 8,
            goal: x & 1 != 0,
            impasse: x & 2 != 0,
        }
    }

    /// Mark an identifier as a goal (state) and/or impasse.
    pub fn mark(&mut self, id: Symbol, goal: bool, impasse: bool) {
        if let Symbol::Id(i) = id {
            let x = &mut self.ids[i as usize];
            *x = (*x & !3) | u64::from(goal) | (u64::from(impasse) << 1);
        }
    }

    /// Whether `s` is a goal identifier.
    pub fn is_goal(&self, s: Symbol) -> bool {
        matches!(s, Symbol::Id(i) if self.ids[i as usize] & 1 != 0)
    }

    /// Whether `s` is an impasse identifier.
    pub fn is_impasse(&self, s: Symbol) -> bool {
        matches!(s, Symbol::Id(i) if self.ids[i as usize] & 2 != 0)
    }

    /// Size of the identifier table (live identifiers and free entries).
    pub fn id_count(&self) -> usize {
        self.ids.len()
    }

    /// Soar's counter for `letter`, i.e. the number the last identifier with it got.
    pub fn counter(&self, letter: char) -> u64 {
        self.counters[(id_letter(letter) as u8 - b'A') as usize]
    }

    /// A printable view of a symbol (`S1`, `foo`, `|with space|`, `3`, `1.5`).
    pub fn display(&self, s: Symbol) -> SymbolDisplay<'_> {
        SymbolDisplay {
            table: self,
            sym: s,
        }
    }

    /// The symbol as plain text, strings without quoting (what `(write)` prints).
    pub fn to_text(&self, s: Symbol) -> String {
        match s {
            Symbol::Str(i) => self.text(i).to_owned(),
            _ => self.display(s).to_string(),
        }
    }
}

fn id_letter(c: char) -> char {
    let u = c.to_ascii_uppercase();
    if u.is_ascii_uppercase() { u } else { 'I' }
}

/// Formats a symbol as Soar prints it.
pub struct SymbolDisplay<'a> {
    table: &'a Symbols,
    sym: Symbol,
}

impl fmt::Display for SymbolDisplay<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.sym {
            Symbol::Id(i) => {
                let info = self.table.id_info(i);
                write!(f, "{}{}", info.letter, info.number)
            }
            Symbol::Str(i) => {
                let t = self.table.text(i);
                if needs_bars(t) {
                    write!(f, "|{t}|")
                } else {
                    f.write_str(t)
                }
            }
            Symbol::Int(i) => write!(f, "{i}"),
            Symbol::Float(x) => write!(f, "{}", format_float(x.get())),
        }
    }
}

/// A float as text: the shortest form that reads back as the same number, always with a
/// decimal point so that it reads back as a float (`2.0`, `0.5`, `1e-7`).
pub fn format_float(x: f64) -> String {
    let s = format!("{x:?}");
    if s.contains('.') || s.contains('e') || s.contains("inf") || s.contains("NaN") {
        s
    } else {
        format!("{s}.0")
    }
}

/// Whether a string constant must be written between bars to read back as the same symbol.
pub fn needs_bars(t: &str) -> bool {
    if t.is_empty() {
        return true;
    }
    let plain = t
        .chars()
        .all(|c| c.is_ascii_alphanumeric() || "-_*$%&=<>?!/@:.+".contains(c));
    if !plain {
        return true;
    }
    let first = t.as_bytes()[0];
    // Would read as a number, a variable, or an identifier.
    t.parse::<f64>().is_ok()
        || (first == b'<' && t.ends_with('>'))
        || (first.is_ascii_alphabetic()
            && t.len() > 1
            && t[1..].bytes().all(|b| b.is_ascii_digit()))
}

/// Soar's relational comparison: numbers compare numerically across int and float, strings
/// lexically; other pairs are unordered (`None`), so every ordering test fails on them.
pub fn compare(table: &Symbols, a: Symbol, b: Symbol) -> Option<Ordering> {
    match (a, b) {
        (Symbol::Int(x), Symbol::Int(y)) => Some(x.cmp(&y)),
        (Symbol::Str(x), Symbol::Str(y)) => Some(table.text(x).cmp(table.text(y))),
        _ => match (a.as_f64(), b.as_f64()) {
            (Some(x), Some(y)) => x.partial_cmp(&y),
            _ => None,
        },
    }
}
