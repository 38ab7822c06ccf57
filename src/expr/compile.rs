//! Tokens into a [`Program`], by recursive descent with the precedence of maths (and of
//! Python, MATLAB and Julia), loosest first:
//!
//! ```text
//! formula    = sum [ comparison sum ]          comparisons do not chain
//! sum        = product { (+ | -) product }      left to right
//! product    = signed { (* | /) signed }        left to right
//! signed     = { + | - } power                  -t^2 is -(t^2)
//! power      = atom { ^ { + | - } atom }        right to left: 2^3^2 is 2^9, 2^-t^2 is 2^(-(t^2))
//! atom       = number | name | function ( formula { , formula } ) | ( formula )
//! ```
//!
//! Chains of operators are loops, so the work and the machine stack are linear in the
//! formula's length; only parentheses and calls recurse, at most [`MAX_NESTING`] deep.

use super::lex::{Kind, Token};
use super::program::{Comparison, Op, Program};
use super::vocabulary::{self, Function};

/// How deep parentheses and calls may nest.
pub const MAX_NESTING: usize = 256;

/// The program of `tokens`, whose names are `variables` (by index) and the vocabulary's
/// constants; or the first mistake, as a sentence naming its column.
pub fn compile(tokens: &[Token<'_>], variables: &[&str]) -> Result<Program, String> {
    let mut parser = Parser {
        tokens,
        at: 0,
        variables,
        program: Program::default(),
        nesting: 0,
    };
    parser.formula()?;
    if let Some(token) = parser.peek() {
        return Err(match token.kind {
            Kind::Close => format!("the ')' at column {} closes nothing", token.column),
            Kind::Comma => format!(
                "the ',' at column {} separates nothing: commas belong in a call such as max(a, b)",
                token.column
            ),
            _ => format!("unexpected `{}` at column {}", token.text, token.column),
        });
    }
    Ok(parser.program)
}

struct Parser<'t, 'a> {
    tokens: &'t [Token<'a>],
    at: usize,
    variables: &'t [&'t str],
    program: Program,
    nesting: usize,
}

impl<'t, 'a> Parser<'t, 'a> {
    fn peek(&self) -> Option<&'t Token<'a>> {
        self.tokens.get(self.at)
    }

    /// The next token if it is one of `operators`.
    fn operator(&mut self, operators: &[&str]) -> Option<&'a str> {
        match self.peek()?.kind {
            Kind::Operator(op) if operators.contains(&op) => {
                self.at += 1;
                Some(op)
            }
            _ => None,
        }
    }

    fn formula(&mut self) -> Result<(), String> {
        self.sum()?;
        let Some(token) = self.peek() else {
            return Ok(());
        };
        let Kind::Operator(op) = token.kind else {
            return Ok(());
        };
        let Some(comparison) = Comparison::from_operator(op) else {
            return Ok(());
        };
        self.at += 1;
        self.sum()?;
        if let Some(next) = self.peek()
            && let Kind::Operator(second) = next.kind
            && Comparison::from_operator(second).is_some()
        {
            return Err(format!(
                "comparisons do not chain (`{op}` at column {}, `{second}` at column {}): \
                 write (a < t)*(t < b) for a < t < b",
                token.column, next.column
            ));
        }
        self.program.push(Op::Compare(comparison));
        Ok(())
    }

    fn sum(&mut self) -> Result<(), String> {
        self.product()?;
        while let Some(op) = self.operator(&["+", "-"]) {
            self.product()?;
            self.program
                .push(if op == "+" { Op::Add } else { Op::Subtract });
        }
        Ok(())
    }

    fn product(&mut self) -> Result<(), String> {
        self.signed()?;
        while let Some(op) = self.operator(&["*", "/"]) {
            self.signed()?;
            self.program
                .push(if op == "*" { Op::Multiply } else { Op::Divide });
        }
        Ok(())
    }

    /// Leading signs: how many minus signs (pluses change nothing).
    fn signs(&mut self) -> usize {
        let mut minus = 0;
        while let Some(op) = self.operator(&["+", "-"]) {
            minus += usize::from(op == "-");
        }
        minus
    }

    fn negate(&mut self, minus: usize) {
        if minus % 2 == 1 {
            self.program.push(Op::Negate);
        }
    }

    fn signed(&mut self) -> Result<(), String> {
        let minus = self.signs();
        self.power()?;
        self.negate(minus);
        Ok(())
    }

    /// `a ^ ±b ^ ±c …`: the atoms are pushed left to right, then the powers (and each
    /// exponent's signs) applied from the right.
    fn power(&mut self) -> Result<(), String> {
        self.atom()?;
        let mut exponent_signs = Vec::new();
        while self.operator(&["^"]).is_some() {
            exponent_signs.push(self.signs());
            self.atom()?;
        }
        let Some((&last, rest)) = exponent_signs.split_last() else {
            return Ok(());
        };
        self.negate(last);
        for &minus in rest.iter().rev() {
            self.program.push(Op::Power);
            self.negate(minus);
        }
        self.program.push(Op::Power);
        Ok(())
    }

    fn atom(&mut self) -> Result<(), String> {
        let Some(token) = self.peek() else {
            return Err(match self.tokens.last() {
                Some(last) => format!(
                    "the formula ends after `{}` (column {}) where a value should follow",
                    last.text, last.column
                ),
                None => "the formula is empty".into(),
            });
        };
        self.at += 1;
        match token.kind {
            Kind::Number => {
                let value: f64 = token.text.parse().map_err(|_| {
                    format!(
                        "`{}` at column {} is not a number",
                        token.text, token.column
                    )
                })?;
                self.program.push(Op::Constant(value));
                Ok(())
            }
            Kind::Word => self.name(token),
            Kind::Open => {
                self.nested(token, |parser| parser.formula())?;
                self.close(token)
            }
            _ => Err(format!(
                "a value is missing before `{}` at column {}",
                token.text, token.column
            )),
        }
    }

    /// Runs `inner` one level deeper, refusing past [`MAX_NESTING`].
    fn nested(
        &mut self,
        token: &Token<'_>,
        inner: impl FnOnce(&mut Self) -> Result<(), String>,
    ) -> Result<(), String> {
        if self.nesting == MAX_NESTING {
            return Err(format!(
                "parentheses and calls nest deeper than {MAX_NESTING} levels at column {}",
                token.column
            ));
        }
        self.nesting += 1;
        let result = inner(self);
        self.nesting -= 1;
        result
    }

    /// The `)` that closes `open`.
    fn close(&mut self, open: &Token<'_>) -> Result<(), String> {
        match self.peek() {
            Some(token) if token.kind == Kind::Close => {
                self.at += 1;
                Ok(())
            }
            Some(token) => Err(format!(
                "expected `)` for the '(' at column {}, found `{}` at column {}",
                open.column, token.text, token.column
            )),
            None => Err(format!("the '(' at column {} is never closed", open.column)),
        }
    }

    fn name(&mut self, token: &Token<'_>) -> Result<(), String> {
        let called = self.peek().is_some_and(|next| next.kind == Kind::Open);
        if called {
            let Some(function) = vocabulary::function(token.text) else {
                return Err(format!(
                    "`{}` at column {} is not a function",
                    token.text, token.column
                ));
            };
            return self.call(token, function);
        }
        if let Some(index) = self.variables.iter().position(|v| *v == token.text) {
            self.program.push(Op::Variable(index));
            return Ok(());
        }
        if let Some(value) = vocabulary::constant(token.text) {
            self.program.push(Op::Constant(value));
            return Ok(());
        }
        if vocabulary::function(token.text).is_some() {
            return Err(format!(
                "`{0}` at column {1} is a function: write {0}(…)",
                token.text, token.column
            ));
        }
        Err(format!(
            "unknown name `{}` at column {}",
            token.text, token.column
        ))
    }

    /// `name ( formula { , formula } )`, the `(` next.
    fn call(&mut self, name: &Token<'_>, function: Function) -> Result<(), String> {
        let open = &self.tokens[self.at];
        self.at += 1;
        let mut count = 0;
        self.nested(open, |parser| {
            loop {
                parser.formula()?;
                count += 1;
                if let Function::Fold(f) = function
                    && count > 1
                {
                    parser.program.push(Op::Binary(f));
                }
                match parser.peek() {
                    Some(token) if token.kind == Kind::Comma => parser.at += 1,
                    _ => return Ok(()),
                }
            }
        })?;
        self.close(open)?;
        let (wanted, fits) = match function {
            Function::Unary(_) => ("1 value", count == 1),
            Function::Binary(_) => ("2 values", count == 2),
            Function::Fold(_) => ("2 or more values", count >= 2),
        };
        if !fits {
            return Err(format!(
                "{}() at column {} takes {wanted}, not {count}",
                name.text, name.column
            ));
        }
        match function {
            Function::Unary(f) => self.program.push(Op::Unary(f)),
            Function::Binary(f) => self.program.push(Op::Binary(f)),
            Function::Fold(_) => {}
        }
        Ok(())
    }
}
