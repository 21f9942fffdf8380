//! Expressions in one variable `s`, compiled once and evaluated on jets.
//!
//! The language: numbers (`2`, `0.5`, `.5`, `1e-3`, `2.5E+4`), the variable `s`, the constant
//! `pi`, `+ − * / ^`, unary `−` and `+`, parentheses, and the functions `sin cos tan exp log
//! sqrt abs` (`log` is the natural logarithm; `abs` is differentiable only away from 0).
//! Precedence from low to high: `+ −`, then `* /`, then unary signs, then `^`; `^` is right
//! associative and binds tighter than a leading minus, so `-s^2 = -(s^2)` and `2^3^2 = 2^9`;
//! its exponent may carry a sign (`2^-s`). Implicit multiplication (`2s`) is an error.
//!
//! [`Expr::parse`] compiles a string into a postfix program with every constant subexpression
//! folded (so `20*cos(0.1*s)` is four instructions: push `s`, scale, cos, scale), and
//! [`Expr::eval_jet`] runs it on a jet of `s` with a fixed-size stack: no allocation, no
//! recursion, the same IEEE operations natively and in wasm (the transcendental functions are
//! std's, as for every other path). `x ^ c` with a constant integer `c` is repeated
//! multiplication (exact for negative bases), with another constant `c` it is the power
//! recurrence, and with an exponent that depends on `s` it is `exp(c·log x)`.
//!
//! Errors ([`ExprError`]) are one line with a 1-based character position. Nesting is capped
//! ([`MAX_DEPTH`] levels, [`MAX_STACK`] pending operands), so no input can overflow the stack.
//!
//! Why not the `exmex` crate (the suggestion), measured with exmex 0.20.5 on this
//! crate's `Jet<5>` through an `ops_factory!` (release build, x86-64, a shared machine): it
//! builds for wasm32 and evaluates the paper's three coordinates in 327 ns without allocating
//! (up to 32 nodes; beyond that its `SmallVec`s allocate on every evaluation). This evaluator
//! does the same three in about 180 ns, and a whole `eval::<3>` (composition included) in
//! 185–250 ns, so speed alone decides nothing. What decides: exmex's parse errors carry no
//! position and read as its internals (`"20*cos(*s)"` → "we have 2 ops and 2 node. we always
//! need one more node than op.", `"foo(s)"` → "wlog a number/variable cannot be on the right
//! of a closing parenthesis"), and it accepts any variable name (`t` for `s`), so the keyed,
//! positioned errors scenarios need would take a second tokenizer of our own anyway; its
//! operator factories are per concrete type, so the const-generic `Jet<N>` needs one parsed
//! expression per order; and it would add regex, lazy_static, smallvec and num-traits to a
//! core that depends on glam, serde, toml and thiserror only.

// Series arithmetic reads best as index loops over the coefficients.
#![allow(clippy::needless_range_loop)]

use core::fmt;

use serde::{Deserialize, Deserializer, Serialize, Serializer};

use crate::jet::Jet;
use crate::math;

/// Deepest nesting of parentheses, functions and signs an expression may have.
pub const MAX_DEPTH: usize = 64;

/// Most operands an expression may hold pending at once (the evaluator's stack size).
pub const MAX_STACK: usize = 32;

/// The functions an expression may call.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Func {
    /// `sin`.
    Sin,
    /// `cos`.
    Cos,
    /// `tan`.
    Tan,
    /// `exp`.
    Exp,
    /// `log`, the natural logarithm.
    Log,
    /// `sqrt`.
    Sqrt,
    /// `abs` (differentiable only away from 0).
    Abs,
}

impl Func {
    /// Every function, by name.
    pub const ALL: [(&'static str, Func); 7] = [
        ("sin", Func::Sin),
        ("cos", Func::Cos),
        ("tan", Func::Tan),
        ("exp", Func::Exp),
        ("log", Func::Log),
        ("sqrt", Func::Sqrt),
        ("abs", Func::Abs),
    ];

    fn by_name(name: &str) -> Option<Func> {
        Self::ALL.iter().find(|(n, _)| *n == name).map(|(_, f)| *f)
    }

    fn apply_f64(self, x: f64) -> f64 {
        match self {
            Func::Sin => math::sin_cos(x).0,
            Func::Cos => math::sin_cos(x).1,
            Func::Tan => math::tan(x),
            Func::Exp => math::exp(x),
            Func::Log => math::ln(x),
            Func::Sqrt => x.sqrt(),
            Func::Abs => x.abs(),
        }
    }

    #[inline(never)]
    fn apply<const K: usize>(self, x: Jet<K>) -> Jet<K> {
        match self {
            Func::Sin => x.sin_cos().0,
            Func::Cos => x.sin_cos().1,
            Func::Tan => {
                let (s, c) = x.sin_cos();
                s / c
            }
            Func::Exp => x.exp(),
            Func::Log => x.ln(),
            Func::Sqrt => x.sqrt(),
            Func::Abs => x.abs(),
        }
    }
}

/// One instruction of the postfix program. `…C(c)` forms take a folded constant operand.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Op {
    /// Push `s`.
    Var,
    /// Push a constant (only as a whole program: constants are otherwise folded into ops).
    Const(f64),
    Add,
    Sub,
    Mul,
    Div,
    /// `x ^ y`, both depending on `s`: `exp(y log x)`.
    Pow,
    Neg,
    AddC(f64),
    /// `x − c`.
    SubC(f64),
    /// `c − x`.
    RSubC(f64),
    MulC(f64),
    /// `x / c`.
    DivC(f64),
    /// `c / x`.
    RDivC(f64),
    /// `x ^ n`, integer `n`.
    PowI(i32),
    /// `x ^ c`, real `c`.
    PowF(f64),
    /// `c ^ x`.
    RPowC(f64),
    Func(Func),
}

/// What a parsed subexpression is: a folded constant (no code emitted) or code on the stack.
#[derive(Clone, Copy, Debug)]
enum Val {
    Const(f64),
    /// Code that leaves one value on the stack; `affine` when it is `a + b·s` for sure.
    Code {
        affine: bool,
    },
}

/// A malformed expression: what and where, as one line.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ExprError {
    /// 1-based character position in the source (one past the end for "found the end").
    pub position: usize,
    /// What is wrong, without the position.
    pub message: String,
    /// The source, escaped and shortened for display.
    excerpt: String,
}

impl fmt::Display for ExprError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} at position {} in {}",
            self.message, self.position, self.excerpt
        )
    }
}

impl std::error::Error for ExprError {}

/// A compiled expression in `s`. Compares, prints and serialises as its source text.
#[derive(Clone, Debug)]
pub struct Expr {
    source: String,
    code: Vec<Op>,
    max_height: usize,
    depends_on_s: bool,
    affine: bool,
}

impl Expr {
    /// Parse and compile `source`.
    pub fn parse(source: &str) -> Result<Expr, ExprError> {
        let mut p = Parser {
            src: source,
            pos: 0,
            code: Vec::new(),
            height: 0,
            max_height: 0,
            depth: 0,
        };
        let parsed = p.expr().and_then(|v| {
            p.skip_ws();
            match p.peek() {
                None => Ok(v),
                Some(')') => Err(p.error_here("unmatched `)`".to_string())),
                Some(c) => Err(p.error_here(format!(
                    "expected an operator or the end, found `{}`",
                    c.escape_debug()
                ))),
            }
        });
        let v = parsed.map_err(|(at, message)| ExprError {
            position: source[..at.min(source.len())].chars().count() + 1,
            message,
            excerpt: excerpt(source),
        })?;
        let (code, max_height, depends_on_s, affine) = match v {
            Val::Const(c) => (vec![Op::Const(c)], 1, false, true),
            Val::Code { affine } => (p.code, p.max_height, true, affine),
        };
        Ok(Expr {
            source: source.to_string(),
            code,
            max_height,
            depends_on_s,
            affine,
        })
    }

    /// The source text.
    pub fn source(&self) -> &str {
        &self.source
    }

    /// Whether `s` appears in the folded expression. `false` means constant for sure; `true`
    /// may still be constant (`s - s`, `0*s`).
    pub fn depends_on_s(&self) -> bool {
        self.depends_on_s
    }

    /// Whether the expression is `a + b·s` by construction (sums, differences and constant
    /// multiples of `s` and constants). `false` may still be affine (`(s^2)^0.5` for `s > 0`).
    pub fn is_affine(&self) -> bool {
        self.affine
    }

    /// The value at `s`.
    pub fn eval(&self, s: f64) -> f64 {
        self.eval_jet(Jet::<1>::constant(s)).value()
    }

    /// The expression on a jet of `s`: its value and derivatives with respect to whatever the
    /// jet differentiates by. Allocation-free; `K ≤` [`crate::jet::MAX_ORDER`].
    #[inline]
    pub fn eval_jet<const K: usize>(&self, s: Jet<K>) -> Jet<K> {
        if self.max_height <= 4 {
            self.run::<K, 4>(s)
        } else if self.max_height <= 8 {
            self.run::<K, 8>(s)
        } else {
            self.run::<K, MAX_STACK>(s)
        }
    }

    #[inline(always)]
    fn run<const K: usize, const S: usize>(&self, s: Jet<K>) -> Jet<K> {
        let mut st = [Jet::<K>::constant(0.0); S];
        // `h` is the stack height; the compiler proved every pop has an operand and that the
        // height never exceeds `max_height ≤ S`.
        let mut h = 0usize;
        for op in &self.code {
            match *op {
                Op::Var => {
                    st[h] = s;
                    h += 1;
                }
                Op::Const(c) => {
                    st[h] = Jet::constant(c);
                    h += 1;
                }
                Op::Add | Op::Sub | Op::Mul | Op::Div | Op::Pow => {
                    h -= 1;
                    let (a, b) = (st[h - 1], st[h]);
                    st[h - 1] = match *op {
                        Op::Add => a + b,
                        Op::Sub => a - b,
                        Op::Mul => a * b,
                        Op::Div => a / b,
                        _ => (b * a.ln()).exp(),
                    };
                }
                Op::Neg => st[h - 1] = -st[h - 1],
                Op::AddC(c) => st[h - 1] = st[h - 1] + c,
                Op::SubC(c) => st[h - 1] = st[h - 1] - c,
                Op::RSubC(c) => st[h - 1] = c - st[h - 1],
                Op::MulC(c) => st[h - 1] = st[h - 1] * c,
                Op::DivC(c) => st[h - 1] = div_const(st[h - 1], c),
                Op::RDivC(c) => st[h - 1] = Jet::constant(c) / st[h - 1],
                Op::PowI(n) => st[h - 1] = st[h - 1].powi(n),
                Op::PowF(c) => st[h - 1] = st[h - 1].powf(c),
                Op::RPowC(c) => st[h - 1] = (st[h - 1] * math::ln(c)).exp(),
                Op::Func(f) => st[h - 1] = f.apply(st[h - 1]),
            }
        }
        st[0]
    }
}

/// Coefficient-wise `x / c` (correctly rounded, unlike multiplying by `1/c`).
#[inline(always)]
fn div_const<const K: usize>(x: Jet<K>, c: f64) -> Jet<K> {
    let mut out = x.c;
    for k in 0..K {
        out[k] = x.c[k] / c;
    }
    Jet { c: out }
}

/// The source as a quoted, escaped string of at most 60 characters.
fn excerpt(source: &str) -> String {
    const MAX: usize = 60;
    if source.chars().count() <= MAX {
        format!("{source:?}")
    } else {
        let head: String = source.chars().take(MAX).collect();
        format!("{head:?}…")
    }
}

impl PartialEq for Expr {
    fn eq(&self, other: &Self) -> bool {
        self.source == other.source
    }
}

impl fmt::Display for Expr {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.source)
    }
}

impl core::str::FromStr for Expr {
    type Err = ExprError;
    fn from_str(s: &str) -> Result<Self, ExprError> {
        Expr::parse(s)
    }
}

impl Serialize for Expr {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.serialize_str(&self.source)
    }
}

impl<'de> Deserialize<'de> for Expr {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let text = String::deserialize(deserializer)?;
        Expr::parse(&text).map_err(serde::de::Error::custom)
    }
}

/// A parse failure: byte offset and message.
type PResult<T> = Result<T, (usize, String)>;

/// Recursive descent with the recursion bounded by [`MAX_DEPTH`]; sums and products loop.
struct Parser<'a> {
    src: &'a str,
    /// Byte offset of the next character.
    pos: usize,
    code: Vec<Op>,
    height: usize,
    max_height: usize,
    depth: usize,
}

impl Parser<'_> {
    fn peek(&self) -> Option<char> {
        self.src[self.pos..].chars().next()
    }

    fn skip_ws(&mut self) {
        while let Some(c) = self.peek() {
            if c.is_whitespace() {
                self.pos += c.len_utf8();
            } else {
                break;
            }
        }
    }

    fn error_here(&self, message: String) -> (usize, String) {
        (self.pos, message)
    }

    fn found(&self) -> String {
        match self.peek() {
            None => "the end".to_string(),
            Some(c) => format!("`{}`", c.escape_debug()),
        }
    }

    /// `term (('+' | '-') term)*`
    fn expr(&mut self) -> PResult<Val> {
        let mut v = self.term()?;
        loop {
            self.skip_ws();
            let op = match self.peek() {
                Some('+') => Op::Add,
                Some('-') => Op::Sub,
                _ => return Ok(v),
            };
            self.pos += 1;
            let r = self.term()?;
            v = self.binary(op, v, r);
        }
    }

    /// `unary (('*' | '/') unary)*`
    fn term(&mut self) -> PResult<Val> {
        let mut v = self.unary()?;
        loop {
            self.skip_ws();
            let op = match self.peek() {
                Some('*') => Op::Mul,
                Some('/') => Op::Div,
                _ => return Ok(v),
            };
            self.pos += 1;
            let r = self.unary()?;
            v = self.binary(op, v, r);
        }
    }

    /// `('-' | '+') unary | power`; every recursion passes here, so the depth is counted here.
    fn unary(&mut self) -> PResult<Val> {
        self.skip_ws();
        if self.depth >= MAX_DEPTH {
            return Err(self.error_here(format!("nested more than {MAX_DEPTH} levels deep")));
        }
        self.depth += 1;
        let v = match self.peek() {
            Some('-') => {
                self.pos += 1;
                match self.unary()? {
                    Val::Const(c) => Val::Const(-c),
                    code @ Val::Code { .. } => {
                        self.code.push(Op::Neg);
                        code
                    }
                }
            }
            Some('+') => {
                self.pos += 1;
                self.unary()?
            }
            _ => self.power()?,
        };
        self.depth -= 1;
        Ok(v)
    }

    /// `atom ('^' unary)?` (right associative through `unary`).
    fn power(&mut self) -> PResult<Val> {
        let base = self.atom()?;
        self.skip_ws();
        if self.peek() != Some('^') {
            return Ok(base);
        }
        self.pos += 1;
        let exponent = self.unary()?;
        Ok(self.binary(Op::Pow, base, exponent))
    }

    /// A number, `s`, `pi`, `f(expr)` or `(expr)`.
    fn atom(&mut self) -> PResult<Val> {
        self.skip_ws();
        let start = self.pos;
        match self.peek() {
            Some(c) if c.is_ascii_digit() || c == '.' => self.number(),
            Some(c) if c.is_ascii_alphabetic() || c == '_' => {
                let rest = &self.src[start..];
                let len = rest
                    .find(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
                    .unwrap_or(rest.len());
                let name = &rest[..len];
                self.pos += len;
                match name {
                    "s" => {
                        self.push_var(start)?;
                        return Ok(Val::Code { affine: true });
                    }
                    "pi" => return Ok(Val::Const(core::f64::consts::PI)),
                    _ => {}
                }
                self.skip_ws();
                let called = self.peek() == Some('(');
                let Some(func) = Func::by_name(name) else {
                    let names: Vec<&str> = Func::ALL.iter().map(|(n, _)| *n).collect();
                    return Err((
                        start,
                        if called {
                            format!("unknown function `{name}` (known: {})", names.join(", "))
                        } else {
                            format!(
                                "unknown name `{name}` (the variable is `s`, the constant `pi`)"
                            )
                        },
                    ));
                };
                if !called {
                    return Err(self.error_here(format!(
                        "expected `(` after `{name}`, found {}",
                        self.found()
                    )));
                }
                let v = self.parenthesised()?;
                Ok(match v {
                    Val::Const(c) => Val::Const(func.apply_f64(c)),
                    Val::Code { .. } => {
                        self.code.push(Op::Func(func));
                        Val::Code { affine: false }
                    }
                })
            }
            Some('(') => self.parenthesised(),
            _ => Err(self.error_here(format!("expected an operand, found {}", self.found()))),
        }
    }

    /// `'(' expr ')'`, at a `(`.
    fn parenthesised(&mut self) -> PResult<Val> {
        let open = self.pos;
        self.pos += 1;
        let v = self.expr()?;
        self.skip_ws();
        if self.peek() == Some(')') {
            self.pos += 1;
            Ok(v)
        } else {
            let open_at = self.src[..open].chars().count() + 1;
            Err(self.error_here(format!(
                "expected `)` closing the `(` at position {open_at}, found {}",
                self.found()
            )))
        }
    }

    /// `digits ['.' digits] [('e' | 'E') ['+' | '-'] digits]`, or starting at the `.`.
    fn number(&mut self) -> PResult<Val> {
        let start = self.pos;
        let bytes = self.src.as_bytes();
        let digits = |mut i: usize| {
            while i < bytes.len() && bytes[i].is_ascii_digit() {
                i += 1;
            }
            i
        };
        let mut i = digits(start);
        let mut mantissa_digits = i - start;
        if i < bytes.len() && bytes[i] == b'.' {
            let j = digits(i + 1);
            mantissa_digits += j - (i + 1);
            i = j;
        }
        if mantissa_digits == 0 {
            return Err((start, "expected a digit in the number".to_string()));
        }
        if i < bytes.len() && (bytes[i] == b'e' || bytes[i] == b'E') {
            let mut j = i + 1;
            if j < bytes.len() && (bytes[j] == b'+' || bytes[j] == b'-') {
                j += 1;
            }
            let k = digits(j);
            if k == j {
                return Err((
                    start,
                    format!(
                        "malformed number `{}` (an exponent needs digits)",
                        &self.src[start..k]
                    ),
                ));
            }
            i = k;
        }
        self.pos = i;
        match self.src[start..i].parse::<f64>() {
            // Rust reads `1e999` as infinity: a number too large for f64 is an error, not ∞.
            Ok(x) if x.is_infinite() => Err((
                start,
                format!(
                    "the number `{}` overflows (larger than {:e})",
                    &self.src[start..i],
                    f64::MAX
                ),
            )),
            Ok(x) => Ok(Val::Const(x)),
            Err(_) => Err((start, format!("malformed number `{}`", &self.src[start..i]))),
        }
    }

    fn push_var(&mut self, at: usize) -> PResult<()> {
        if self.height >= MAX_STACK {
            return Err((
                at,
                format!("more than {MAX_STACK} operands pending (nested too deeply)"),
            ));
        }
        self.code.push(Op::Var);
        self.height += 1;
        self.max_height = self.max_height.max(self.height);
        Ok(())
    }

    /// Combine two operands with a binary operator, folding constants.
    fn binary(&mut self, op: Op, l: Val, r: Val) -> Val {
        match (l, r) {
            (Val::Const(a), Val::Const(b)) => Val::Const(match op {
                Op::Add => a + b,
                Op::Sub => a - b,
                Op::Mul => a * b,
                Op::Div => a / b,
                _ => math::powf(a, b),
            }),
            (Val::Code { affine }, Val::Const(c)) => {
                let (emitted, affine) = match op {
                    Op::Add => (Op::AddC(c), affine),
                    Op::Sub => (Op::SubC(c), affine),
                    Op::Mul => (Op::MulC(c), affine),
                    Op::Div => (Op::DivC(c), affine),
                    _ => {
                        if c.fract() == 0.0 && c.abs() <= 1024.0 {
                            (Op::PowI(c as i32), affine && c == 1.0)
                        } else {
                            (Op::PowF(c), false)
                        }
                    }
                };
                self.code.push(emitted);
                Val::Code { affine }
            }
            (Val::Const(c), Val::Code { affine }) => {
                let (emitted, affine) = match op {
                    Op::Add => (Op::AddC(c), affine),
                    Op::Sub => (Op::RSubC(c), affine),
                    Op::Mul => (Op::MulC(c), affine),
                    Op::Div => (Op::RDivC(c), false),
                    _ => (Op::RPowC(c), false),
                };
                self.code.push(emitted);
                Val::Code { affine }
            }
            (Val::Code { affine: a }, Val::Code { affine: b }) => {
                self.code.push(op);
                self.height -= 1;
                Val::Code {
                    affine: a && b && matches!(op, Op::Add | Op::Sub),
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn constants_fold_and_programs_stay_short() {
        let e = Expr::parse("20*cos(0.1*s)").expect("valid");
        assert_eq!(
            e.code,
            vec![Op::Var, Op::MulC(0.1), Op::Func(Func::Cos), Op::MulC(20.0)]
        );
        let c = Expr::parse("2*pi - sqrt(4)^2").expect("valid");
        assert!(!c.depends_on_s());
        assert_eq!(c.eval(3.0), 2.0 * core::f64::consts::PI - 4.0);
        assert!(Expr::parse("3 - 2*s/4 + 1").expect("valid").is_affine());
        assert!(!Expr::parse("s*s").expect("valid").is_affine());
    }

    #[test]
    fn precedence_and_associativity() {
        let v = |src: &str, s: f64| Expr::parse(src).expect("valid").eval(s);
        assert_eq!(v("-s^2", 3.0), -9.0);
        assert_eq!(v("2^3^2", 0.0), 512.0);
        assert_eq!(v("2^-s", 1.0), 0.5);
        assert_eq!(v("1 - s - s", 1.0), -1.0);
        assert_eq!(v("8 / s / 2", 2.0), 2.0);
        assert_eq!(v("1e-3*s + .5 + 2.5E+1", 1000.0), 26.5);
        assert_eq!(v("s^2", -3.0), 9.0);
        assert_eq!(v("(-s)^3", 2.0), -8.0);
    }

    #[test]
    fn positions_are_one_based_characters() {
        let e = Expr::parse("20*cos(*s)").expect_err("malformed");
        assert_eq!(e.position, 8);
        assert_eq!(
            e.to_string(),
            "expected an operand, found `*` at position 8 in \"20*cos(*s)\""
        );
        assert_eq!(Expr::parse("π*s").expect_err("bad").position, 1);
        assert_eq!(Expr::parse("ππ+").expect_err("bad").position, 1);
        assert_eq!(Expr::parse("s+").expect_err("bad").position, 3);
    }
}
