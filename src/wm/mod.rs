//! Working memory: symbols, identifiers, WMEs with timetags.
