//! Interned symbols: string constants, integers, floats and identifiers such as `S1`.
//!
//! A [`Symbol`] is one `Copy` word; strings and identifiers are indices into the
//! [`Symbols`] table, so equality and hashing never touch text. Floats and integers within
//! ±2⁴⁷ are stored inline, larger integers in a process-wide table. As in Soar, `1` and
//! `1.0` are different symbols for equality tests, while relational tests (`<`, `>=`, ...)
//! compare numbers across the two kinds.

use std::cmp::Ordering;
use std::collections::{BTreeMap, HashMap};
use std::fmt;
use std::num::NonZeroU64;
use std::sync::RwLock;

/// One symbol of working memory, in one machine word.
///
/// Every WME holds three symbols and every preference four, and the decision cycle and
/// the RETE compare and hash them all the time, so a symbol is a NaN-boxed `u64` (8 bytes,
/// 8 in an `Option` too) rather than a tagged enum (16): a float is its own bit pattern
/// (NaNs made one canonical NaN), and identifiers, strings and integers live in the
/// negative quiet-NaN space no float uses, with a 3-bit kind and a 48-bit payload.
/// Integers outside ±2⁴⁷ are kept once in a process-wide table and named by their
/// position there, so equality stays equality of words. [`Symbol::unpack`] gives the
/// [`Unpacked`] view to match on.
///
/// Stored as the bit pattern XOR [`BOXED`]: boxed symbols become small numbers (kind << 48
/// | payload) and no symbol is zero, which gives `Option<Symbol>` its niche.
#[derive(Clone, Copy, PartialEq, Eq, Hash)]
pub struct Symbol(NonZeroU64);

/// The bits of the boxed space: sign, all-ones exponent and the quiet bit.
const BOXED: u64 = 0xFFF8_0000_0000_0000;
/// Payload bits of a boxed symbol.
const PAYLOAD: u64 = (1 << 48) - 1;
const KIND_ID: u64 = 1;
const KIND_STR: u64 = 2;
const KIND_INT: u64 = 3;
const KIND_BIG_INT: u64 = 4;
/// The one NaN a float symbol holds.
const CANONICAL_NAN: u64 = 0x7FF8_0000_0000_0000;

/// A symbol taken apart, to match on (the same variants, order and `Debug` output the
/// symbol had as an enum).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Unpacked {
    /// An identifier (`S1`, `O12`): index into the identifier table.
    Id(u32),
    /// A string constant: index into the string table.
    Str(u32),
    /// An integer constant.
    Int(i64),
    /// A float constant, by its bit pattern.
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

/// Integers too large for a payload, by position. Never freed: it grows by one entry per
/// distinct integer beyond ±2⁴⁷ a process makes (Soar's own functions make none; `rand-int`
/// draws 32-bit values), so only arithmetic that runs into such numbers adds to it.
static BIG_INTS: RwLock<BigInts> = RwLock::new(BigInts {
    values: Vec::new(),
    index: BTreeMap::new(),
});

/// The table behind integers outside a boxed payload's range.
struct BigInts {
    values: Vec<i64>,
    index: BTreeMap<i64, u32>,
}

impl Symbol {
    #[inline]
    const fn boxed(kind: u64, payload: u64) -> Symbol {
        match NonZeroU64::new(kind << 48 | payload) {
            Some(n) => Symbol(n),
            None => panic!("a boxed symbol has a kind"),
        }
    }

    /// The identifier with table index `i`.
    #[inline]
    pub const fn id(i: u32) -> Symbol {
        Symbol::boxed(KIND_ID, i as u64)
    }

    /// The string constant with table index `i` (see [`Symbols::str`]).
    #[inline]
    pub const fn string(i: u32) -> Symbol {
        Symbol::boxed(KIND_STR, i as u64)
    }

    /// An integer constant within ±2⁴⁷ (a compile-time constant; see [`Symbol::int`]).
    #[inline]
    pub const fn small_int(i: i64) -> Symbol {
        assert!(i >= -(1 << 47) && i < (1 << 47), "small_int out of range");
        Symbol::boxed(KIND_INT, i as u64 & PAYLOAD)
    }

    /// An integer constant.
    #[inline]
    pub fn int(i: i64) -> Symbol {
        if (-(1 << 47)..(1 << 47)).contains(&i) {
            Symbol::small_int(i)
        } else {
            Symbol::big_int(i)
        }
    }

    #[cold]
    fn big_int(i: i64) -> Symbol {
        let mut table = BIG_INTS.write().unwrap_or_else(|e| e.into_inner());
        let k = match table.index.get(&i) {
            Some(&k) => k,
            None => {
                let k = table.values.len() as u32;
                table.values.push(i);
                table.index.insert(i, k);
                k
            }
        };
        Symbol::boxed(KIND_BIG_INT, k as u64)
    }

    /// A float symbol.
    #[inline]
    pub fn float(x: f64) -> Symbol {
        // Normalise -0.0 to 0.0 so that the two compare equal as symbols, and every NaN
        // to one, so that a NaN never lands in the boxed space.
        let bits = if x == 0.0 {
            0
        } else if x.is_nan() {
            CANONICAL_NAN
        } else {
            x.to_bits()
        };
        Symbol(NonZeroU64::new(bits ^ BOXED).expect("a float's top bits are never BOXED's"))
    }

    #[inline]
    fn kind_bits(self) -> u64 {
        // Below 2^51 exactly when boxed; a float's stored top bits are never all zero.
        let x = self.0.get();
        if x >> 51 == 0 { x >> 48 } else { 0 }
    }

    /// The symbol as one word: equal symbols give equal words, different ones different
    /// words (hash keys use it).
    #[inline]
    pub fn bits(self) -> u64 {
        self.0.get()
    }

    /// The symbol taken apart, to match on.
    #[inline]
    pub fn unpack(self) -> Unpacked {
        let x = self.0.get();
        let payload = x & PAYLOAD;
        match self.kind_bits() {
            KIND_ID => Unpacked::Id(payload as u32),
            KIND_STR => Unpacked::Str(payload as u32),
            KIND_INT => Unpacked::Int(((payload << 16) as i64) >> 16),
            KIND_BIG_INT => {
                let table = BIG_INTS.read().unwrap_or_else(|e| e.into_inner());
                Unpacked::Int(table.values[payload as usize])
            }
            _ => Unpacked::Float(FloatBits(x ^ BOXED)),
        }
    }

    /// The identifier's table index, if this is an identifier.
    #[inline]
    pub fn as_id(self) -> Option<u32> {
        (self.kind_bits() == KIND_ID).then_some(self.0.get() as u32)
    }

    /// The string's table index, if this is a string constant.
    #[inline]
    pub fn as_str_index(self) -> Option<u32> {
        (self.kind_bits() == KIND_STR).then_some(self.0.get() as u32)
    }

    /// The value of an integer constant.
    #[inline]
    pub fn as_int(self) -> Option<i64> {
        match self.unpack() {
            Unpacked::Int(i) => Some(i),
            _ => None,
        }
    }

    /// Whether this is an identifier.
    #[inline]
    pub fn is_id(self) -> bool {
        self.kind_bits() == KIND_ID
    }

    /// The numeric value of an integer or float symbol.
    #[inline]
    pub fn as_f64(self) -> Option<f64> {
        match self.unpack() {
            Unpacked::Int(i) => Some(i as f64),
            Unpacked::Float(f) => Some(f.get()),
            _ => None,
        }
    }

    /// The kind of symbol, for Soar's `<=>` (same type) test.
    #[inline]
    pub fn kind(self) -> SymbolKind {
        match self.kind_bits() {
            KIND_ID => SymbolKind::Id,
            KIND_STR => SymbolKind::Str,
            KIND_INT | KIND_BIG_INT => SymbolKind::Int,
            _ => SymbolKind::Float,
        }
    }
}

impl From<Unpacked> for Symbol {
    fn from(u: Unpacked) -> Symbol {
        match u {
            Unpacked::Id(i) => Symbol::id(i),
            Unpacked::Str(i) => Symbol::string(i),
            Unpacked::Int(i) => Symbol::int(i),
            Unpacked::Float(b) => Symbol::float(b.get()),
        }
    }
}

/// Prints as the enum it was: `Id(3)`, `Str(0)`, `Int(-2)`, `Float(FloatBits(..))`.
impl fmt::Debug for Symbol {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Debug::fmt(&self.unpack(), f)
    }
}

/// The order of [`Unpacked`]: identifiers, strings, integers, floats, each by payload
/// (for maps and canonical listings; Soar's relational tests use [`compare`]).
impl Ord for Symbol {
    fn cmp(&self, other: &Symbol) -> Ordering {
        if self == other {
            return Ordering::Equal;
        }
        self.unpack().cmp(&other.unpack())
    }
}

impl PartialOrd for Symbol {
    fn partial_cmp(&self, other: &Symbol) -> Option<Ordering> {
        Some(self.cmp(other))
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
            return Symbol::string(i);
        }
        let i = self.strings.len() as u32;
        self.strings.push(text.to_owned());
        self.string_index.insert(text.to_owned(), i);
        Symbol::string(i)
    }

    /// The string symbol for `text` if it was ever interned.
    pub fn find_str(&self, text: &str) -> Option<Symbol> {
        self.string_index.get(text).map(|&i| Symbol::string(i))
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
            return Symbol::id(i);
        }
        let i = self.ids.len() as u32;
        self.ids.push(packed);
        Symbol::id(i)
    }

    /// Give back the table entry of an identifier nothing refers to any more: a later
    /// [`Symbols::new_id`] reuses it under a new name (Soar frees its symbols the same way;
    /// only the name counters keep growing). The caller guarantees that no `Symbol` for it
    /// is held anywhere.
    pub fn release_id(&mut self, id: Symbol) {
        if let Some(i) = id.as_id() {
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
        if let Some(i) = id.as_id() {
            let x = &mut self.ids[i as usize];
            *x = (*x & !3) | u64::from(goal) | (u64::from(impasse) << 1);
        }
    }

    /// Whether `s` is a goal identifier.
    pub fn is_goal(&self, s: Symbol) -> bool {
        s.as_id().is_some_and(|i| self.ids[i as usize] & 1 != 0)
    }

    /// Whether `s` is an impasse identifier.
    pub fn is_impasse(&self, s: Symbol) -> bool {
        s.as_id().is_some_and(|i| self.ids[i as usize] & 2 != 0)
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
        match s.unpack() {
            Unpacked::Str(i) => self.text(i).to_owned(),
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
        match self.sym.unpack() {
            Unpacked::Id(i) => {
                let info = self.table.id_info(i);
                write!(f, "{}{}", info.letter, info.number)
            }
            Unpacked::Str(i) => {
                let t = self.table.text(i);
                if needs_bars(t) {
                    write!(f, "|{t}|")
                } else {
                    f.write_str(t)
                }
            }
            Unpacked::Int(i) => write!(f, "{i}"),
            Unpacked::Float(x) => write!(f, "{}", format_float(x.get())),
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
    match (a.unpack(), b.unpack()) {
        (Unpacked::Int(x), Unpacked::Int(y)) => Some(x.cmp(&y)),
        (Unpacked::Str(x), Unpacked::Str(y)) => Some(table.text(x).cmp(table.text(y))),
        _ => match (a.as_f64(), b.as_f64()) {
            (Some(x), Some(y)) => x.partial_cmp(&y),
            _ => None,
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// Any symbol as the enum it stands for: every kind, integers near and beyond the
    /// payload's ±2⁴⁷ and at i64's ends, floats of every bit pattern (NaNs and -0.0 too).
    fn unpacked() -> impl Strategy<Value = Unpacked> {
        prop_oneof![
            any::<u32>().prop_map(Unpacked::Id),
            any::<u32>().prop_map(Unpacked::Str),
            any::<i64>().prop_map(Unpacked::Int),
            (-3i64..3).prop_map(|d| Unpacked::Int((1 << 47) + d)),
            (-3i64..3).prop_map(|d| Unpacked::Int(-(1 << 47) + d)),
            prop_oneof![Just(i64::MIN), Just(i64::MAX), Just(0), Just(-1)].prop_map(Unpacked::Int),
            any::<u64>().prop_map(|b| Unpacked::Float(FloatBits(b))),
            prop_oneof![
                Just(0.0f64),
                Just(-0.0),
                Just(f64::NAN),
                Just(-f64::NAN),
                Just(f64::INFINITY)
            ]
            .prop_map(|x| Unpacked::Float(FloatBits(x.to_bits()))),
        ]
    }

    /// The float a symbol made from `u` holds: -0.0 is 0.0 and every NaN one NaN.
    fn normal(u: Unpacked) -> Unpacked {
        match u {
            Unpacked::Float(b) if b.get() == 0.0 => Unpacked::Float(FloatBits(0)),
            Unpacked::Float(b) if b.get().is_nan() => Unpacked::Float(FloatBits(CANONICAL_NAN)),
            u => u,
        }
    }

    proptest! {
        /// One word loses nothing: a symbol unpacks to what it was made from, its kind and
        /// numeric value are the enum's, and equality, order and `Debug` are the enum's.
        #[test]
        fn a_symbol_is_the_enum_it_packs(a in unpacked(), b in unpacked()) {
            let (sa, sb) = (Symbol::from(a), Symbol::from(b));
            let (na, nb) = (normal(a), normal(b));
            prop_assert_eq!(sa.unpack(), na);
            prop_assert_eq!(sa == sb, na == nb);
            prop_assert_eq!(sa.bits() == sb.bits(), na == nb);
            prop_assert_eq!(sa.cmp(&sb), na.cmp(&nb));
            prop_assert_eq!(format!("{sa:?}"), format!("{na:?}"));
            let kind = match na {
                Unpacked::Id(_) => SymbolKind::Id,
                Unpacked::Str(_) => SymbolKind::Str,
                Unpacked::Int(_) => SymbolKind::Int,
                Unpacked::Float(_) => SymbolKind::Float,
            };
            prop_assert_eq!(sa.kind(), kind);
            prop_assert_eq!(sa.is_id(), matches!(na, Unpacked::Id(_)));
            match na {
                Unpacked::Id(i) => prop_assert_eq!(sa.as_id(), Some(i)),
                Unpacked::Str(i) => prop_assert_eq!(sa.as_str_index(), Some(i)),
                Unpacked::Int(i) => {
                    prop_assert_eq!(sa.as_int(), Some(i));
                    prop_assert_eq!(sa.as_f64(), Some(i as f64));
                }
                Unpacked::Float(f) => {
                    prop_assert_eq!(sa.as_f64().map(f64::to_bits), Some(f.0));
                    prop_assert_eq!(sa.as_int(), None);
                }
            }
        }
    }

    #[test]
    fn one_and_one_point_zero_stay_different_symbols_and_an_option_is_one_word() {
        assert_ne!(Symbol::int(1), Symbol::float(1.0));
        assert_eq!(Symbol::float(-0.0), Symbol::float(0.0));
        assert_eq!(Symbol::int(i64::MAX), Symbol::int(i64::MAX));
        assert_ne!(Symbol::int(i64::MAX), Symbol::int(i64::MAX - 1));
        assert_eq!(std::mem::size_of::<Symbol>(), 8);
        assert_eq!(std::mem::size_of::<Option<Symbol>>(), 8);
        assert_eq!(Symbol::small_int(-5), Symbol::int(-5));
    }
}
