//! Working memory: symbols, identifiers and WMEs with timetags.
//!
//! # Brief overview
//! [`Symbols`] interns strings and names identifiers; [`WorkingMemory`] stores [`Wme`]s in
//! an arena indexed by [`WmeId`] (a `u32`), with a free list so that memory stays flat
//! over long runs. A WME is `(id ^attr value)` plus a flag for acceptable-preference WMEs
//! (what `^operator <o> +` matches) and a timetag. Working memory knows nothing of support
//! or preferences: the kernel decides what enters and leaves it.
//!
//! ```
//! use cognicell::wm::{Symbols, WorkingMemory};
//! let mut syms = Symbols::new();
//! let mut wm = WorkingMemory::new();
//! let s1 = syms.new_id('s');
//! let name = syms.str("name");
//! let hanoi = syms.str("hanoi");
//! let w = wm.add(s1, name, hanoi, false);
//! assert_eq!(wm.get(w).unwrap().timetag(), 1);
//! assert_eq!(syms.display(s1).to_string(), "S1");
//! wm.remove(w);
//! assert!(wm.get(w).is_none());
//! ```

mod symbol;
mod wme;

pub use symbol::{
    FloatBits, IdInfo, Symbol, SymbolDisplay, SymbolKind, Symbols, Unpacked, compare, format_float,
    needs_bars,
};
pub use wme::{Wme, WmeId, WorkingMemory};
