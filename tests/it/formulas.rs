//! Formulas compute what they say: random expressions are built as trees here, printed with
//! the fewest parentheses the precedence of maths allows (and some spare ones), parsed by
//! armsim, and compared with the tree evaluated in this file. The same f64 operations in
//! the same order give the same bits, so any misreading of precedence, associativity,
//! signs or a call's arguments shows as a difference.

use armsim::expr::Expression;

/// xorshift64*: a fixed sequence, so a failure can be replayed.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }

    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }

    fn chance(&mut self, percent: usize) -> bool {
        self.below(100) < percent
    }
}

#[derive(Debug, Clone, Copy)]
enum Binary {
    Add,
    Sub,
    Mul,
    Div,
    Pow,
    Less,
    LessEqual,
    Greater,
    GreaterEqual,
    Equal,
    NotEqual,
}

/// An expression tree with its own evaluation.
#[derive(Debug, Clone)]
enum Tree {
    /// A literal as written, with its value.
    Number(&'static str, f64),
    Variable(usize),
    Negate(Box<Tree>),
    Binary(Binary, Box<Tree>, Box<Tree>),
    Call(&'static str, Vec<Tree>),
}

const NUMBERS: [(&str, f64); 12] = [
    ("2", 2.0),
    ("1", 1.0),
    ("0", 0.0),
    ("0.5", 0.5),
    (".25", 0.25),
    ("3.", 3.0),
    ("1e3", 1000.0),
    ("1.5e-3", 0.0015),
    ("2.5E+2", 250.0),
    ("pi", std::f64::consts::PI),
    ("e", std::f64::consts::E),
    ("deg", std::f64::consts::PI / 180.0),
];

const VARIABLES: [&str; 3] = ["t", "x", "theta1"];

type One = (&'static str, fn(f64) -> f64);
type Two = (&'static str, fn(f64, f64) -> f64);

const UNARY: [One; 26] = [
    ("abs", f64::abs),
    ("signum", f64::signum),
    ("sin", f64::sin),
    ("cos", f64::cos),
    ("tan", f64::tan),
    ("asin", f64::asin),
    ("acos", f64::acos),
    ("atan", f64::atan),
    ("sinh", f64::sinh),
    ("cosh", f64::cosh),
    ("tanh", f64::tanh),
    ("asinh", f64::asinh),
    ("acosh", f64::acosh),
    ("atanh", f64::atanh),
    ("floor", f64::floor),
    ("round", f64::round),
    ("ceil", f64::ceil),
    ("trunc", f64::trunc),
    ("fract", f64::fract),
    ("exp", f64::exp),
    ("sqrt", f64::sqrt),
    ("cbrt", f64::cbrt),
    ("ln", f64::ln),
    ("log", f64::ln),
    ("log2", f64::log2),
    ("log10", f64::log10),
];

const SEVERAL: [Two; 4] = [
    ("atan2", f64::atan2),
    ("min", f64::min),
    ("max", f64::max),
    ("hypot", f64::hypot),
];

/// Binding strength, loosest first: what a subtree must reach to go without parentheses.
const COMPARISON: u8 = 1;
const SUM: u8 = 2;
const PRODUCT: u8 = 3;
const SIGNED: u8 = 4;
const POWER: u8 = 5;
const ATOM: u8 = 6;

impl Tree {
    fn random(rng: &mut Rng, depth: usize) -> Tree {
        if depth == 0 || rng.chance(20) {
            return if rng.chance(50) {
                let (text, value) = NUMBERS[rng.below(NUMBERS.len())];
                Tree::Number(text, value)
            } else {
                Tree::Variable(rng.below(VARIABLES.len()))
            };
        }
        use Binary::*;
        let kind = rng.below(20);
        match kind {
            0..=2 => Tree::Negate(Box::new(Tree::random(rng, depth - 1))),
            3..=13 => {
                let ops = [Add, Add, Sub, Sub, Mul, Mul, Div, Pow, Pow];
                let comparisons = [Less, LessEqual, Greater, GreaterEqual, Equal, NotEqual];
                let op = if rng.chance(10) {
                    comparisons[rng.below(comparisons.len())]
                } else {
                    ops[rng.below(ops.len())]
                };
                let a = Box::new(Tree::random(rng, depth - 1));
                let b = Box::new(Tree::random(rng, depth - 1));
                Tree::Binary(op, a, b)
            }
            _ if rng.chance(60) => {
                let (name, _) = UNARY[rng.below(UNARY.len())];
                Tree::Call(name, vec![Tree::random(rng, depth - 1)])
            }
            _ => {
                let (name, _) = SEVERAL[rng.below(SEVERAL.len())];
                let count = if name == "atan2" { 2 } else { 2 + rng.below(3) };
                let args = (0..count).map(|_| Tree::random(rng, depth - 1)).collect();
                Tree::Call(name, args)
            }
        }
    }

    fn eval(&self, vars: &[f64]) -> f64 {
        let truth = |b: bool| if b { 1.0 } else { 0.0 };
        match self {
            Tree::Number(_, value) => *value,
            Tree::Variable(i) => vars[*i],
            Tree::Negate(a) => -a.eval(vars),
            Tree::Binary(op, a, b) => {
                let (a, b) = (a.eval(vars), b.eval(vars));
                match op {
                    Binary::Add => a + b,
                    Binary::Sub => a - b,
                    Binary::Mul => a * b,
                    Binary::Div => a / b,
                    Binary::Pow => a.powf(b),
                    Binary::Less => truth(a < b),
                    Binary::LessEqual => truth(a <= b),
                    Binary::Greater => truth(a > b),
                    Binary::GreaterEqual => truth(a >= b),
                    Binary::Equal => truth(a == b),
                    Binary::NotEqual => truth(a != b),
                }
            }
            Tree::Call(name, args) => {
                let values: Vec<f64> = args.iter().map(|a| a.eval(vars)).collect();
                if let Some((_, f)) = UNARY.iter().find(|(n, _)| n == name) {
                    return f(values[0]);
                }
                let (_, f) = SEVERAL.iter().find(|(n, _)| n == name).unwrap();
                values[1..].iter().fold(values[0], |acc, &v| f(acc, v))
            }
        }
    }

    /// How tightly the printed tree binds.
    fn strength(&self) -> u8 {
        match self {
            Tree::Number(..) | Tree::Variable(_) | Tree::Call(..) => ATOM,
            Tree::Negate(_) => SIGNED,
            Tree::Binary(op, ..) => match op {
                Binary::Add | Binary::Sub => SUM,
                Binary::Mul | Binary::Div => PRODUCT,
                Binary::Pow => POWER,
                _ => COMPARISON,
            },
        }
    }

    /// Prints with parentheses where `self` binds less than `needed`, and at random
    /// elsewhere; spaces at random.
    fn print(&self, needed: u8, rng: &mut Rng, out: &mut String) {
        let wrap = self.strength() < needed || rng.chance(5);
        if wrap {
            out.push('(');
        }
        let space = |rng: &mut Rng, out: &mut String| {
            if rng.chance(30) {
                out.push(' ');
            }
        };
        match self {
            Tree::Number(text, _) => out.push_str(text),
            Tree::Variable(i) => out.push_str(VARIABLES[*i]),
            Tree::Negate(a) => {
                out.push('-');
                space(rng, out);
                // `-a^b` is -(a^b) and `--a` is -(-a); `-(a*b)` needs its parentheses.
                a.print(SIGNED, rng, out);
            }
            Tree::Binary(op, a, b) => {
                let (symbol, left, right) = match op {
                    // Left to right: a right operand of the same strength needs parentheses.
                    Binary::Add => ("+", SUM, PRODUCT),
                    Binary::Sub => ("-", SUM, PRODUCT),
                    Binary::Mul => ("*", PRODUCT, SIGNED),
                    Binary::Div => ("/", PRODUCT, SIGNED),
                    // Right to left, and a signed exponent needs none: 2^-t.
                    Binary::Pow => ("^", ATOM, SIGNED),
                    Binary::Less => ("<", SUM, SUM),
                    Binary::LessEqual => ("<=", SUM, SUM),
                    Binary::Greater => (">", SUM, SUM),
                    Binary::GreaterEqual => (">=", SUM, SUM),
                    Binary::Equal => ("==", SUM, SUM),
                    Binary::NotEqual => ("!=", SUM, SUM),
                };
                a.print(left, rng, out);
                space(rng, out);
                out.push_str(symbol);
                space(rng, out);
                b.print(right, rng, out);
            }
            Tree::Call(name, args) => {
                out.push_str(name);
                out.push('(');
                for (k, arg) in args.iter().enumerate() {
                    if k > 0 {
                        out.push(',');
                        space(rng, out);
                    }
                    arg.print(COMPARISON, rng, out);
                }
                out.push(')');
            }
        }
        if wrap {
            out.push(')');
        }
    }
}

fn same(a: f64, b: f64) -> bool {
    a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan())
}

#[test]
fn random_formulas_agree_with_an_independent_evaluator() {
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    let points = [[0.1, -0.7, 1.3], [2.5, 0.3, -0.4], [-1.2, 4.0, 0.0]];
    let mut checked = 0;
    let mut folded = 0;
    while checked < 5000 {
        let depth = 1 + rng.below(6);
        let tree = Tree::random(&mut rng, depth);
        let mut text = String::new();
        tree.print(COMPARISON, &mut rng, &mut text);
        let parsed = match Expression::parse(&text, &VARIABLES) {
            Ok(parsed) => parsed,
            // A formula without variables must be finite to be accepted.
            Err(armsim::expr::ExprError::NotFinite { value, .. }) => {
                assert!(same(value, tree.eval(&[0.0; 3])), "{text}");
                continue;
            }
            Err(e) => panic!("{text}: {e}"),
        };
        folded += usize::from(parsed.as_constant().is_some());
        for vars in &points {
            let (want, got) = (tree.eval(vars), parsed.eval(vars));
            assert!(
                same(want, got),
                "{text} at {vars:?}: want {want}, got {got}"
            );
        }
        checked += 1;
    }
    // The generator makes both kinds.
    assert!(folded > 100 && folded < 4000, "{folded} constant formulas");
}

#[test]
fn the_cases_that_were_wrong() {
    let at = |text: &str, t: f64| Expression::parse(text, &["t"]).unwrap().eval(&[t]);
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-15 * b.abs().max(1.0);
    // Calls around sums of three or more terms.
    assert!(close(at("sin(t+1+1)", 0.1), 2.1f64.sin()));
    assert!(close(
        at("10*sin(t+pi/2+0)", 0.1),
        10.0 * (0.1 + std::f64::consts::FRAC_PI_2).sin()
    ));
    assert!(close(at("exp(1+t*1+1)", 0.1), 2.1f64.exp()));
    assert_eq!(at("ln(-1+t*0+1)", 0.1), f64::NEG_INFINITY);
    // Unary minus binds more loosely than ^.
    assert_eq!(at("-t^2", 3.0), -9.0);
    assert_eq!(at("-2^2", 0.0), -4.0);
    assert_eq!(at("(-2)^2", 0.0), 4.0);
    assert!(close(at("exp(-t^2)", 2.0), (-4.0f64).exp()));
    assert_eq!(at("2^-1", 0.0), 0.5);
    assert_eq!(at("2^3^2", 0.0), 512.0);
    assert_eq!(at("t - -t", 1.5), 3.0);
    // Scientific notation.
    assert_eq!(at("1e3*t", 0.5), 500.0);
    assert!(close(at("1.5e-3*t", 2.0), 3e-3));
    // Calls of several arguments.
    assert_eq!(at("max(t, 1, 3)", 2.0), 3.0);
    assert_eq!(at("min(t+1+1, 10)", 2.0), 4.0);
    assert!(close(at("atan2(t, 1)", 1.0), std::f64::consts::FRAC_PI_4));
}

#[test]
fn parsing_is_linear_and_nesting_is_bounded() {
    // 10^5 terms of each chain parse (the old parser took minutes for these); the time is
    // measured in benches/simulation.rs, not here.
    let n = 100_000;
    let sum = vec!["t"; n].join("+");
    assert_eq!(
        Expression::parse(&sum, &["t"]).unwrap().eval(&[1.0]),
        n as f64
    );
    let powers = vec!["1"; n].join("^");
    assert_eq!(
        Expression::parse(&powers, &["t"]).unwrap().as_constant(),
        Some(1.0)
    );
    let tower = format!("{}^2", vec!["t"; n].join("^"));
    assert_eq!(Expression::parse(&tower, &["t"]).unwrap().eval(&[1.0]), 1.0);
    let signs = format!("{}t", "-".repeat(n));
    assert_eq!(Expression::parse(&signs, &["t"]).unwrap().eval(&[2.0]), 2.0);
    // Nesting has a limit, said at once rather than after minutes or a stack overflow.
    let nested = format!("{}t{}", "min(1, ".repeat(50_000), ")".repeat(50_000));
    let refused = Expression::parse(&nested, &["t"]).unwrap_err().to_string();
    assert!(
        refused.contains("nest deeper than 256 levels"),
        "{}",
        &refused[refused.len() - 80..]
    );
    // Every mistake is found in one pass too, and the error lists the first ten.
    let unknown = format!("{}t{}", "sinn(".repeat(50_000), ")".repeat(50_000));
    let refused = Expression::parse(&unknown, &["t"]).unwrap_err().to_string();
    assert!(refused.contains(": 50001 problems: (1) unknown function `sinn` at column 1;"));
    assert!(refused.ends_with("… and 49991 more"), "{refused}");
    // Beside the formula it quotes.
    let said = refused.len() - unknown.len();
    assert!(said < 2_000, "{said} characters");
    let deep = format!("{}t{}", "min(1, ".repeat(200), ")".repeat(200));
    assert_eq!(Expression::parse(&deep, &["t"]).unwrap().eval(&[2.0]), 1.0);
}

#[test]
fn any_text_is_parsed_or_refused_without_a_panic() {
    let pieces = [
        "t", "x", "1", "2.5", "1e3", "e", "pi", "sin", "min", "atan2", "(", ")", ",", "+", "-",
        "*", "/", "^", "**", "<", "<=", "==", "=", "!", "%", " ", ".", "°", "θ", "1.2.3",
    ];
    let mut rng = Rng(7);
    for _ in 0..20_000 {
        let count = 1 + rng.below(12);
        let text: String = (0..count)
            .map(|_| pieces[rng.below(pieces.len())])
            .collect();
        if let Ok(parsed) = Expression::parse(&text, &["t", "x"]) {
            let _ = parsed.eval(&[0.5, -1.0]);
            let _ = parsed.eval(&[]);
        }
    }
}
