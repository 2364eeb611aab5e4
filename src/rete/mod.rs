//! The RETE matcher: alpha and beta networks that turn WME changes into match-set changes.
