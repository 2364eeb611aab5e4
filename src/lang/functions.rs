//! The right-hand-side functions the kernel supports, in one place: names, how many
//! arguments each takes, and whether it is a stand-alone action, a value, or both.

/// How a function may be used on a right-hand side.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Usage {
    /// Only as a stand-alone action: `(write ...)`, `(halt)`.
    Action,
    /// Only as a value: `(+ <x> 1)`, `(crlf)`.
    Value,
    /// Either.
    Both,
}

/// One known RHS function.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Function {
    /// Its name as written in a production.
    pub name: &'static str,
    /// Fewest arguments.
    pub min_args: usize,
    /// Most arguments (`None`: any number).
    pub max_args: Option<usize>,
    /// Where it may be used.
    pub usage: Usage,
}

const fn f(name: &'static str, min_args: usize, max_args: Option<usize>, usage: Usage) -> Function {
    Function {
        name,
        min_args,
        max_args,
        usage,
    }
}

/// Every RHS function the kernel supports (the argument counts and usages are Soar 9.6's).
pub const KNOWN: &[Function] = &[
    f("write", 0, None, Usage::Action),
    f("crlf", 0, Some(0), Usage::Value),
    f("halt", 0, Some(0), Usage::Action),
    f("interrupt", 0, Some(0), Usage::Action),
    f("succeeded", 0, None, Usage::Action),
    f("failed", 0, None, Usage::Action),
    f("+", 0, None, Usage::Value),
    f("-", 1, None, Usage::Value),
    f("*", 0, None, Usage::Value),
    f("/", 1, None, Usage::Value),
    f("div", 2, Some(2), Usage::Value),
    f("mod", 2, Some(2), Usage::Value),
    f("abs", 1, Some(1), Usage::Value),
    f("int", 1, Some(1), Usage::Value),
    f("float", 1, Some(1), Usage::Value),
    f("string", 1, Some(1), Usage::Value),
    f("concat", 0, None, Usage::Value),
    f("make-constant-symbol", 0, None, Usage::Value),
    f("timestamp", 0, Some(0), Usage::Value),
    f("rand-int", 0, Some(2), Usage::Value),
    f("rand-float", 0, Some(1), Usage::Value),
    f("ifeq", 4, Some(4), Usage::Value),
    f("strlen", 1, Some(1), Usage::Value),
    f("trim", 1, Some(1), Usage::Value),
    f("dont-learn", 1, Some(1), Usage::Action),
    f("force-learn", 1, Some(1), Usage::Action),
    f("exec", 1, None, Usage::Both),
    f("cmd", 1, None, Usage::Both),
    f("log", 1, None, Usage::Action),
    f("trace", 0, None, Usage::Action),
    f("dc", 0, Some(0), Usage::Value),
    f("min", 1, None, Usage::Value),
    f("max", 1, None, Usage::Value),
    f("sqrt", 1, Some(1), Usage::Value),
    f("sin", 1, Some(1), Usage::Value),
    f("cos", 1, Some(1), Usage::Value),
    f("atan2", 2, Some(2), Usage::Value),
    f("capitalize-symbol", 1, Some(1), Usage::Value),
];

/// The known function with this name, if any.
pub fn lookup(name: &str) -> Option<&'static Function> {
    KNOWN.iter().find(|f| f.name == name)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_unique_and_found() {
        for (i, a) in KNOWN.iter().enumerate() {
            assert!(
                KNOWN[i + 1..].iter().all(|b| b.name != a.name),
                "{}",
                a.name
            );
            assert_eq!(lookup(a.name), Some(a));
        }
        assert!(lookup("no-such-function").is_none());
    }
}
