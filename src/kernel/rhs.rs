//! Right-hand-side functions: `write`, arithmetic, `concat`, `halt`, `succeeded`, ...
//!
//! Which functions exist, and their argument counts, is said once, in
//! `lang::functions::KNOWN` (the checker rejects anything else before a production loads);
//! this file implements exactly that list, which a test below holds it to.
//!
//! Every function takes evaluated arguments and returns a symbol or nothing; a bad
//! argument is an error string the kernel reports as a warning, skipping the action (as
//! Soar does), never a panic.

use crate::wm::{Symbol, SymbolKind, Symbols, Unpacked, format_float};
use rand::RngExt;
use rand::rngs::ChaCha8Rng;

/// How a right-hand side asked the run to stop.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Halt {
    /// `(halt)`
    Halted,
    /// `(interrupt)`
    Interrupted,
    /// `(succeeded)`: Soar's test harness, passed.
    Succeeded,
    /// `(failed)`: Soar's test harness, failed.
    Failed,
}

/// What a function may touch.
pub struct FnCtx<'a> {
    /// The symbol table.
    pub syms: &'a mut Symbols,
    /// The agent's seeded generator.
    pub rng: &'a mut ChaCha8Rng,
    /// Text written by `(write)`.
    pub out: &'a mut String,
    /// Set by `(halt)` and friends.
    pub halt: &'a mut Option<Halt>,
    /// Counter for `(make-constant-symbol)`.
    pub gensym: &'a mut u64,
    /// The current decision count (for `(dc)` and `(timestamp)`).
    pub decisions: u64,
}

fn num(s: Symbol, f: &str) -> Result<f64, String> {
    s.as_f64().ok_or_else(|| format!("({f}) needs numbers"))
}

fn int(s: Symbol, f: &str) -> Result<i64, String> {
    s.as_int().ok_or_else(|| format!("({f}) needs integers"))
}

fn arith(name: &str, args: &[Symbol]) -> Result<Symbol, String> {
    let all_int = args.iter().all(|a| a.kind() == SymbolKind::Int);
    if args.iter().any(|a| a.as_f64().is_none()) {
        return Err(format!("({name}) needs numbers"));
    }
    if all_int && name != "/" {
        // Every argument is an integer: fold them as they are (no copy).
        let mut ints = args.iter().map(|a| a.as_int().unwrap_or(0));
        let r = match name {
            "+" => ints.fold(0i64, |a, b| a.wrapping_add(b)),
            "*" => ints.fold(1i64, |a, b| a.wrapping_mul(b)),
            "-" => match (ints.next(), args.len()) {
                (None, _) => return Err("(-) needs an argument".into()),
                (Some(x), 1) => x.wrapping_neg(),
                (Some(x), _) => ints.fold(x, |a, b| a.wrapping_sub(b)),
            },
            _ => unreachable!(),
        };
        return Ok(Symbol::int(r));
    }
    let fs: Vec<f64> = args.iter().filter_map(|a| a.as_f64()).collect();
    let r = match name {
        "+" => fs.iter().sum(),
        "*" => fs.iter().product(),
        "-" => match fs.as_slice() {
            [] => return Err("(-) needs an argument".into()),
            [x] => -x,
            [x, rest @ ..] => rest.iter().fold(*x, |a, b| a - b),
        },
        "/" => match fs.as_slice() {
            [] => return Err("(/) needs an argument".into()),
            [x] => {
                if *x == 0.0 {
                    return Err("(/) divides by zero".into());
                }
                1.0 / x
            }
            [x, rest @ ..] => {
                if rest.contains(&0.0) {
                    return Err("(/) divides by zero".into());
                }
                rest.iter().fold(*x, |a, b| a / b)
            }
        },
        _ => unreachable!(),
    };
    Ok(Symbol::float(r))
}

/// Call function `name` on evaluated arguments.
pub fn call(name: &str, args: &[Symbol], cx: &mut FnCtx) -> Result<Option<Symbol>, String> {
    let text = |cx: &FnCtx, s: Symbol| cx.syms.to_text(s);
    let one = |f: &str| -> Result<Symbol, String> {
        args.first()
            .copied()
            .ok_or_else(|| format!("({f}) needs an argument"))
    };
    let r = match name {
        "write" | "log" | "trace" => {
            for a in args {
                let t = text(cx, *a);
                cx.out.push_str(&t);
            }
            return Ok(None);
        }
        "crlf" => cx.syms.str("\n"),
        "halt" => {
            *cx.halt = Some(Halt::Halted);
            return Ok(None);
        }
        "interrupt" => {
            *cx.halt = Some(Halt::Interrupted);
            return Ok(None);
        }
        "succeeded" => {
            *cx.halt = Some(Halt::Succeeded);
            return Ok(None);
        }
        "failed" => {
            *cx.halt = Some(Halt::Failed);
            return Ok(None);
        }
        "+" | "-" | "*" | "/" => arith(name, args)?,
        "div" | "mod" => {
            let [a, b] = args else {
                return Err(format!("({name}) needs two integers"));
            };
            let (a, b) = (int(*a, name)?, int(*b, name)?);
            if b == 0 {
                return Err(format!("({name}) divides by zero"));
            }
            Symbol::int(if name == "div" {
                a.wrapping_div(b)
            } else {
                a.wrapping_rem(b)
            })
        }
        "abs" => {
            let s = one(name)?;
            match s.as_int() {
                Some(i) => Symbol::int(i.wrapping_abs()),
                None => Symbol::float(num(s, name)?.abs()),
            }
        }
        "min" | "max" => {
            if args.is_empty() {
                return Err(format!("({name}) needs arguments"));
            }
            let mut best = args[0];
            for a in &args[1..] {
                let (x, y) = (num(*a, name)?, num(best, name)?);
                if (name == "min" && x < y) || (name == "max" && x > y) {
                    best = *a;
                }
            }
            num(best, name)?;
            best
        }
        "sqrt" | "sin" | "cos" => {
            let x = num(one(name)?, name)?;
            Symbol::float(match name {
                "sqrt" => x.sqrt(),
                "sin" => x.sin(),
                _ => x.cos(),
            })
        }
        "atan2" => {
            let [a, b] = args else {
                return Err("(atan2) needs two numbers".into());
            };
            Symbol::float(num(*a, name)?.atan2(num(*b, name)?))
        }
        "int" => {
            let s = one(name)?;
            match s.unpack() {
                Unpacked::Int(_) => s,
                Unpacked::Float(f) => Symbol::int(f.get().trunc() as i64),
                _ => {
                    let t = text(cx, s);
                    match t.trim().parse::<f64>() {
                        Ok(x) => Symbol::int(x.trunc() as i64),
                        Err(_) => return Err(format!("(int) cannot convert {t}")),
                    }
                }
            }
        }
        "float" => {
            let s = one(name)?;
            match s.unpack() {
                Unpacked::Int(i) => Symbol::float(i as f64),
                Unpacked::Float(_) => s,
                _ => {
                    let t = text(cx, s);
                    match t.trim().parse::<f64>() {
                        Ok(x) => Symbol::float(x),
                        Err(_) => return Err(format!("(float) cannot convert {t}")),
                    }
                }
            }
        }
        "string" => {
            let s = one(name)?;
            let t = match s.unpack() {
                Unpacked::Float(f) => format_float(f.get()),
                _ => text(cx, s),
            };
            cx.syms.str(&t)
        }
        "concat" => {
            let t: String = args.iter().map(|a| text(cx, *a)).collect();
            cx.syms.str(&t)
        }
        "capitalize-symbol" => {
            let t = text(cx, one(name)?);
            let mut c = t.chars();
            let up: String = c
                .next()
                .map(|f| f.to_uppercase().chain(c).collect())
                .unwrap_or_default();
            cx.syms.str(&up)
        }
        "make-constant-symbol" => {
            let prefix: String = if args.is_empty() {
                "constant".into()
            } else {
                args.iter().map(|a| text(cx, *a)).collect()
            };
            loop {
                *cx.gensym += 1;
                let cand = format!("{prefix}{}", cx.gensym);
                if cx.syms.find_str(&cand).is_none() {
                    break cx.syms.str(&cand);
                }
            }
        }
        "timestamp" | "dc" => Symbol::int(cx.decisions as i64),
        // Soar's ranges: [0, n] for a positive n, otherwise (no argument, or n <= 0)
        // a 32-bit signed integer.
        "rand-int" => {
            let n = match args.first() {
                Some(a) => match a.unpack() {
                    Unpacked::Float(f) => f.get() as i64,
                    _ => int(*a, name)?,
                },
                None => 0,
            };
            if n > 0 {
                Symbol::int(cx.rng.random_range(0..=n))
            } else {
                Symbol::int(cx.rng.random_range(i32::MIN as i64..=i32::MAX as i64))
            }
        }
        // [0, n] for a positive n, otherwise [0, 1].
        "rand-float" => {
            let n = match args.first() {
                Some(a) => num(*a, name)?,
                None => 0.0,
            };
            let x = cx.rng.random::<f64>();
            Symbol::float(if n > 0.0 { x * n } else { x })
        }
        "ifeq" => {
            let [a, b, t, f] = args else {
                return Err("(ifeq) needs four arguments".into());
            };
            if a == b { *t } else { *f }
        }
        "strlen" => {
            let t = text(cx, one(name)?);
            Symbol::int(t.chars().count() as i64)
        }
        "trim" => {
            let t = text(cx, one(name)?);
            cx.syms.str(t.trim())
        }
        "dont-learn" | "force-learn" => return Ok(None),
        "exec" | "cmd" => {
            return Err(format!(
                "({name}) is not available: cognicell runs no external commands"
            ));
        }
        _ => return Err(format!("unknown right-hand-side function ({name})")),
    };
    Ok(Some(r))
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    /// Run `f` with a fresh function context (seed 1).
    fn with_cx<T>(f: impl FnOnce(&mut FnCtx<'_>) -> T) -> T {
        let mut syms = Symbols::new();
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let (mut out, mut halt, mut gensym) = (String::new(), None, 0);
        let mut cx = FnCtx {
            syms: &mut syms,
            rng: &mut rng,
            out: &mut out,
            halt: &mut halt,
            gensym: &mut gensym,
            decisions: 1,
        };
        f(&mut cx)
    }

    /// `+ - *` on integers fold with wrapping arithmetic (any argument count); a float
    /// anywhere, or `/`, gives a float; `-` of one argument negates, of none is an error.
    #[test]
    fn arithmetic_folds_its_arguments() {
        let ints = |xs: &[i64]| xs.iter().map(|&x| Symbol::int(x)).collect::<Vec<_>>();
        with_cx(|cx| {
            let mut rng = ChaCha8Rng::seed_from_u64(7);
            for _ in 0..500 {
                let n = rng.random_range(1..5);
                let xs: Vec<i64> = (0..n)
                    .map(|_| match rng.random_range(0..4) {
                        0 => i64::MIN,
                        1 => i64::MAX,
                        _ => rng.random_range(-1000..1000),
                    })
                    .collect();
                let a = ints(&xs);
                let sum = xs.iter().fold(0i64, |s, x| s.wrapping_add(*x));
                let prod = xs.iter().fold(1i64, |s, x| s.wrapping_mul(*x));
                let diff = if n == 1 {
                    xs[0].wrapping_neg()
                } else {
                    xs[1..].iter().fold(xs[0], |s, x| s.wrapping_sub(*x))
                };
                assert_eq!(call("+", &a, cx), Ok(Some(Symbol::int(sum))), "{xs:?}");
                assert_eq!(call("*", &a, cx), Ok(Some(Symbol::int(prod))), "{xs:?}");
                assert_eq!(call("-", &a, cx), Ok(Some(Symbol::int(diff))), "{xs:?}");
            }
            assert_eq!(call("+", &[], cx), Ok(Some(Symbol::int(0))));
            assert!(call("-", &[], cx).is_err());
            let mixed = [Symbol::int(1), Symbol::float(2.5)];
            assert_eq!(call("+", &mixed, cx), Ok(Some(Symbol::float(3.5))));
            assert_eq!(call("/", &ints(&[7, 2]), cx), Ok(Some(Symbol::float(3.5))));
        });
    }

    /// Every function `lang` accepts is implemented here: called with plausible arguments,
    /// none answers "unknown function".
    #[test]
    fn implements_every_function_lang_knows() {
        with_cx(|cx| {
            for f in crate::lang::functions::KNOWN {
                let n = f.max_args.unwrap_or(f.min_args.max(1)).max(f.min_args);
                let args = vec![Symbol::int(2); n];
                if let Err(e) = call(f.name, &args, cx) {
                    assert!(!e.starts_with("unknown"), "{}: {e}", f.name);
                }
            }
            assert_eq!(
                call("no-such-fn", &[], cx),
                Err("unknown right-hand-side function (no-such-fn)".to_owned())
            );
        });
    }

    /// Soar's ranges: `(rand-int n)` is in [0, n] for a positive n and a 32-bit signed
    /// integer otherwise (no argument, zero, a negative bound, even the most negative);
    /// `(rand-float n)` is in [0, n] for a positive n, else in [0, 1].
    #[test]
    fn rand_int_and_rand_float_draw_from_soars_ranges() {
        let draw = |f: &str, args: &[Symbol]| {
            with_cx(|cx| {
                (0..200)
                    .map(|_| call(f, args, cx).unwrap().unwrap())
                    .collect::<Vec<_>>()
            })
        };
        let int32 = i32::MIN as i64..=i32::MAX as i64;
        for args in [
            vec![],
            vec![Symbol::int(0)],
            vec![Symbol::int(-5)],
            vec![Symbol::int(i64::MIN)],
        ] {
            let xs = draw("rand-int", &args);
            assert!(
                xs.iter()
                    .all(|x| x.as_int().is_some_and(|i| int32.contains(&i))),
                "{args:?}"
            );
            // Not only the non-positive half: the range is the whole of a 32-bit integer.
            assert!(xs.iter().any(|x| x.as_int().unwrap() > 0), "{args:?}");
            assert!(xs.iter().any(|x| x.as_int().unwrap() < 0), "{args:?}");
        }
        let xs = draw("rand-int", &[Symbol::int(3)]);
        assert!(xs.iter().all(|x| (0..=3).contains(&x.as_int().unwrap())));
        assert!((0..=3).all(|k| xs.contains(&Symbol::int(k))));
        let xs = draw("rand-float", &[Symbol::int(10)]);
        assert!(xs.iter().all(|x| x.kind() == SymbolKind::Float));
        assert!(
            xs.iter()
                .all(|x| (0.0..=10.0).contains(&x.as_f64().unwrap()))
        );
        assert!(xs.iter().any(|x| x.as_f64().unwrap() > 1.0));
        let xs = draw("rand-float", &[]);
        assert!(
            xs.iter()
                .all(|x| (0.0..=1.0).contains(&x.as_f64().unwrap()))
        );
    }
}
