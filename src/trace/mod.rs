//! Trace events and their writers (Soar-style text, JSON Lines).
