//! The small expression language of study metrics and scenario conditions: arithmetic (`+ - * / ^`, unary minus, parentheses),
//! comparisons (`< <= > >= == !=`, giving 1 or 0), `&&`, `||`, numbers, names (`Component.variable`,
//! `time`, a factor, another metric) and calls `f(arg, ..., key = value)`.

use anyhow::{anyhow, bail, Result};

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Op {
    Add,
    Sub,
    Mul,
    Div,
    Pow,
    Lt,
    Le,
    Gt,
    Ge,
    Eq,
    Ne,
    And,
    Or,
}

impl Op {
    pub fn apply(self, a: f64, b: f64) -> f64 {
        let t = |c: bool| c as i32 as f64;
        match self {
            Op::Add => a + b,
            Op::Sub => a - b,
            Op::Mul => a * b,
            Op::Div => a / b,
            Op::Pow => a.powf(b),
            Op::Lt => t(a < b),
            Op::Le => t(a <= b),
            Op::Gt => t(a > b),
            Op::Ge => t(a >= b),
            Op::Eq => t(a == b),
            Op::Ne => t(a != b),
            Op::And => t(a != 0.0 && b != 0.0),
            Op::Or => t(a != 0.0 || b != 0.0),
        }
    }
    pub fn is_comparison(self) -> bool {
        matches!(self, Op::Lt | Op::Le | Op::Gt | Op::Ge)
    }
}

#[derive(Clone, Debug, PartialEq)]
pub enum Ast {
    Num(f64),
    Name(String),
    Neg(Box<Ast>),
    Bin(Op, Box<Ast>, Box<Ast>),
    Call { name: String, args: Vec<Ast>, kwargs: Vec<(String, Ast)> },
}

#[derive(Clone, Debug, PartialEq)]
enum Tok {
    Num(f64),
    Name(String),
    Op(&'static str),
    LParen,
    RParen,
    Comma,
    Assign,
}

fn tokenize(s: &str) -> Result<Vec<Tok>> {
    let b = s.as_bytes();
    let mut i = 0;
    let mut out = Vec::new();
    while i < b.len() {
        let c = b[i] as char;
        if c.is_whitespace() {
            i += 1;
            continue;
        }
        if c.is_ascii_digit() || (c == '.' && i + 1 < b.len() && (b[i + 1] as char).is_ascii_digit()) {
            let st = i;
            while i < b.len() && ((b[i] as char).is_ascii_digit() || b[i] == b'.') {
                i += 1;
            }
            if i < b.len() && (b[i] == b'e' || b[i] == b'E') {
                let mut j = i + 1;
                if j < b.len() && (b[j] == b'+' || b[j] == b'-') {
                    j += 1;
                }
                if j < b.len() && (b[j] as char).is_ascii_digit() {
                    i = j;
                    while i < b.len() && (b[i] as char).is_ascii_digit() {
                        i += 1;
                    }
                }
            }
            let t = &s[st..i];
            out.push(Tok::Num(t.parse().map_err(|_| anyhow!("bad number `{t}`"))?));
            continue;
        }
        if c.is_ascii_alphabetic() || c == '_' {
            let st = i;
            while i < b.len() && ((b[i] as char).is_ascii_alphanumeric() || matches!(b[i], b'_' | b'.' | b'[' | b']')) {
                i += 1;
            }
            out.push(Tok::Name(s[st..i].to_string()));
            continue;
        }
        let two = if i + 1 < b.len() { &s[i..i + 2] } else { "" };
        let op2 = ["<=", ">=", "==", "!=", "&&", "||"].iter().find(|&&o| o == two);
        if let Some(o) = op2 {
            out.push(Tok::Op(o));
            i += 2;
            continue;
        }
        let t = match c {
            '+' => Tok::Op("+"),
            '-' => Tok::Op("-"),
            '*' => Tok::Op("*"),
            '/' => Tok::Op("/"),
            '^' => Tok::Op("^"),
            '<' => Tok::Op("<"),
            '>' => Tok::Op(">"),
            '(' => Tok::LParen,
            ')' => Tok::RParen,
            ',' => Tok::Comma,
            '=' => Tok::Assign,
            _ => bail!("unexpected character `{c}` in `{s}`"),
        };
        out.push(t);
        i += 1;
    }
    Ok(out)
}

struct Parser {
    toks: Vec<Tok>,
    pos: usize,
}

impl Parser {
    fn peek(&self) -> Option<&Tok> {
        self.toks.get(self.pos)
    }
    fn next(&mut self) -> Option<Tok> {
        let t = self.toks.get(self.pos).cloned();
        self.pos += 1;
        t
    }
    fn eat_op(&mut self, ops: &[(&str, Op)]) -> Option<Op> {
        if let Some(Tok::Op(o)) = self.peek() {
            if let Some((_, op)) = ops.iter().find(|(s, _)| s == o) {
                self.pos += 1;
                return Some(*op);
            }
        }
        None
    }
    fn binary(&mut self, level: usize) -> Result<Ast> {
        const LEVELS: [&[(&str, Op)]; 5] = [
            &[("||", Op::Or)],
            &[("&&", Op::And)],
            &[("<", Op::Lt), ("<=", Op::Le), (">", Op::Gt), (">=", Op::Ge), ("==", Op::Eq), ("!=", Op::Ne)],
            &[("+", Op::Add), ("-", Op::Sub)],
            &[("*", Op::Mul), ("/", Op::Div)],
        ];
        if level == LEVELS.len() {
            return self.unary();
        }
        let mut lhs = self.binary(level + 1)?;
        while let Some(op) = self.eat_op(LEVELS[level]) {
            let rhs = self.binary(level + 1)?;
            lhs = Ast::Bin(op, Box::new(lhs), Box::new(rhs));
        }
        Ok(lhs)
    }
    fn unary(&mut self) -> Result<Ast> {
        if self.eat_op(&[("-", Op::Sub)]).is_some() {
            return Ok(Ast::Neg(Box::new(self.unary()?)));
        }
        if self.eat_op(&[("+", Op::Add)]).is_some() {
            return self.unary();
        }
        let base = self.atom()?;
        if self.eat_op(&[("^", Op::Pow)]).is_some() {
            let e = self.unary()?;
            return Ok(Ast::Bin(Op::Pow, Box::new(base), Box::new(e)));
        }
        Ok(base)
    }
    fn atom(&mut self) -> Result<Ast> {
        match self.next() {
            Some(Tok::Num(x)) => Ok(Ast::Num(x)),
            Some(Tok::LParen) => {
                let e = self.binary(0)?;
                match self.next() {
                    Some(Tok::RParen) => Ok(e),
                    _ => bail!("missing `)`"),
                }
            }
            Some(Tok::Name(n)) => {
                if self.peek() != Some(&Tok::LParen) {
                    return Ok(Ast::Name(n));
                }
                self.pos += 1;
                let mut args = Vec::new();
                let mut kwargs = Vec::new();
                if self.peek() == Some(&Tok::RParen) {
                    self.pos += 1;
                    return Ok(Ast::Call { name: n, args, kwargs });
                }
                loop {
                    let is_kw =
                        matches!(self.peek(), Some(Tok::Name(_))) && self.toks.get(self.pos + 1) == Some(&Tok::Assign);
                    if is_kw {
                        let Some(Tok::Name(k)) = self.next() else { unreachable!() };
                        self.pos += 1;
                        kwargs.push((k, self.binary(0)?));
                    } else {
                        if !kwargs.is_empty() {
                            bail!("{n}(): positional argument after a keyword argument");
                        }
                        args.push(self.binary(0)?);
                    }
                    match self.next() {
                        Some(Tok::Comma) => continue,
                        Some(Tok::RParen) => break,
                        _ => bail!("{n}(): expected `,` or `)`"),
                    }
                }
                Ok(Ast::Call { name: n, args, kwargs })
            }
            Some(t) => bail!("unexpected {t:?}"),
            None => bail!("unexpected end of expression"),
        }
    }
}

pub fn parse(s: &str) -> Result<Ast> {
    let mut p = Parser { toks: tokenize(s)?, pos: 0 };
    let e = p.binary(0).map_err(|e| anyhow!("`{s}`: {e}"))?;
    if p.pos != p.toks.len() {
        bail!("`{s}`: unexpected {:?}", p.toks[p.pos]);
    }
    Ok(e)
}

/// Point-wise functions available in every expression.
pub fn apply_function(name: &str, a: &[f64]) -> Option<Result<f64>> {
    let one = |f: fn(f64) -> f64| -> Result<f64> {
        if a.len() != 1 {
            bail!("{name}() takes one argument");
        }
        Ok(f(a[0]))
    };
    let two = |f: fn(f64, f64) -> f64| -> Result<f64> {
        if a.len() != 2 {
            bail!("{name}() takes two arguments");
        }
        Ok(f(a[0], a[1]))
    };
    Some(match name {
        "abs" => one(f64::abs),
        "sqrt" => one(f64::sqrt),
        "exp" => one(f64::exp),
        "ln" => one(f64::ln),
        "log10" => one(f64::log10),
        "sin" => one(f64::sin),
        "cos" => one(f64::cos),
        "tan" => one(f64::tan),
        "deg" => one(f64::to_degrees),
        "rad" => one(f64::to_radians),
        "atan2" => two(f64::atan2),
        "hypot" => two(f64::hypot),
        "min2" => two(f64::min),
        "max2" => two(f64::max),
        _ => return None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn eval(a: &Ast) -> f64 {
        match a {
            Ast::Num(x) => *x,
            Ast::Neg(e) => -eval(e),
            Ast::Bin(op, l, r) => op.apply(eval(l), eval(r)),
            Ast::Call { name, args, .. } => {
                let v: Vec<f64> = args.iter().map(eval).collect();
                apply_function(name, &v).unwrap().unwrap()
            }
            Ast::Name(n) => panic!("{n}"),
        }
    }

    #[test]
    fn precedence_and_associativity() {
        assert_eq!(eval(&parse("1 + 2 * 3").unwrap()), 7.0);
        assert_eq!(eval(&parse("(1 + 2) * 3").unwrap()), 9.0);
        assert_eq!(eval(&parse("8 / 4 / 2").unwrap()), 1.0);
        assert_eq!(eval(&parse("10 - 4 - 3").unwrap()), 3.0);
        assert_eq!(eval(&parse("-2^2").unwrap()), -4.0);
        assert_eq!(eval(&parse("2^3^2").unwrap()), 512.0);
        assert_eq!(eval(&parse("3.6e6 / 1e6").unwrap()), 3.6);
        assert_eq!(eval(&parse("1 < 2 && 3 >= 3").unwrap()), 1.0);
        assert_eq!(eval(&parse("abs(-2) + hypot(3, 4)").unwrap()), 7.0);
    }

    #[test]
    fn names_calls_and_keywords() {
        let a = parse("integral(SolarArray.total_power, from = 3600) / 3.6e6").unwrap();
        let Ast::Bin(Op::Div, l, _) = a else { panic!() };
        let Ast::Call { name, args, kwargs } = *l else { panic!() };
        assert_eq!(name, "integral");
        assert_eq!(args, vec![Ast::Name("SolarArray.total_power".into())]);
        assert_eq!(kwargs, vec![("from".to_string(), Ast::Num(3600.0))]);
        assert!(parse("max(a,").is_err());
        assert!(parse("1 +").is_err());
        assert!(parse("f(x = 1, 2)").is_err());
        assert!(parse("a $ b").is_err());
    }
}
