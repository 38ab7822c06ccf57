//! A parsed formula as a postfix program: each operation pops its operands from a stack of
//! values and pushes its result. Constant operands are folded as the program is built, so a
//! formula without variables is one number and `2*pi*t` multiplies once.

/// A comparison; true is 1, false is 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Comparison {
    Less,
    LessEqual,
    Greater,
    GreaterEqual,
    Equal,
    NotEqual,
}

impl Comparison {
    /// The comparison an operator names.
    pub(crate) fn from_operator(op: &str) -> Option<Self> {
        Some(match op {
            "<" => Self::Less,
            "<=" => Self::LessEqual,
            ">" => Self::Greater,
            ">=" => Self::GreaterEqual,
            "==" => Self::Equal,
            "!=" => Self::NotEqual,
            _ => return None,
        })
    }

    fn apply(self, a: f64, b: f64) -> f64 {
        let truth = match self {
            Self::Less => a < b,
            Self::LessEqual => a <= b,
            Self::Greater => a > b,
            Self::GreaterEqual => a >= b,
            Self::Equal => a == b,
            Self::NotEqual => a != b,
        };
        if truth { 1.0 } else { 0.0 }
    }
}

/// One step of a [`Program`].
#[derive(Debug, Clone, Copy)]
pub enum Op {
    /// Push a number.
    Constant(f64),
    /// Push the variable at this index of the context.
    Variable(usize),
    Negate,
    Add,
    Subtract,
    Multiply,
    Divide,
    /// `a^b`, by `f64::powf`.
    Power,
    Compare(Comparison),
    Unary(fn(f64) -> f64),
    Binary(fn(f64, f64) -> f64),
}

impl Op {
    /// How many values the step pops.
    fn arity(self) -> usize {
        match self {
            Op::Constant(_) | Op::Variable(_) => 0,
            Op::Negate | Op::Unary(_) => 1,
            _ => 2,
        }
    }

    /// The result of a step whose operands are `args` (as many as its arity).
    fn apply(self, args: &[f64], context: &[f64]) -> f64 {
        match self {
            Op::Constant(value) => value,
            Op::Variable(index) => context.get(index).copied().unwrap_or(f64::NAN),
            Op::Negate => -args[0],
            Op::Unary(f) => f(args[0]),
            Op::Add => args[0] + args[1],
            Op::Subtract => args[0] - args[1],
            Op::Multiply => args[0] * args[1],
            Op::Divide => args[0] / args[1],
            Op::Power => args[0].powf(args[1]),
            Op::Compare(c) => c.apply(args[0], args[1]),
            Op::Binary(f) => f(args[0], args[1]),
        }
    }
}

/// Values on the stack that an evaluation keeps on the machine stack; deeper programs
/// (rare: a chain of 30 powers of variables) use the heap.
const INLINE_DEPTH: usize = 32;

/// A formula ready to evaluate.
#[derive(Debug, Clone, Default)]
pub struct Program {
    ops: Vec<Op>,
    /// The deepest the stack gets.
    depth: usize,
    /// The stack's depth after the last op, while building.
    height: usize,
    /// Trailing [`Op::Constant`]s: the values on top of the stack that are known now.
    trailing_constants: usize,
}

impl Program {
    /// Appends `op`, folding it into a constant when all its operands are.
    pub fn push(&mut self, op: Op) {
        let arity = op.arity();
        debug_assert!(
            arity <= self.height,
            "{op:?} pops more than the stack holds"
        );
        let folds = arity > 0 && self.trailing_constants >= arity;
        if folds {
            let mut args = [0.0; 2];
            let first = self.ops.len() - arity;
            for (arg, folded) in args.iter_mut().zip(&self.ops[first..]) {
                if let Op::Constant(value) = folded {
                    *arg = *value;
                }
            }
            self.ops.truncate(first);
            self.trailing_constants -= arity;
            self.height -= arity;
            self.push(Op::Constant(op.apply(&args[..arity], &[])));
            return;
        }
        self.height = self.height - arity + 1;
        self.depth = self.depth.max(self.height);
        self.trailing_constants = match op {
            Op::Constant(_) => self.trailing_constants + 1,
            _ => 0,
        };
        self.ops.push(op);
    }

    /// The value, if the whole program is one number.
    pub fn as_constant(&self) -> Option<f64> {
        match self.ops[..] {
            [Op::Constant(value)] => Some(value),
            _ => None,
        }
    }

    /// The context indices the program reads.
    pub fn variables(&self) -> impl Iterator<Item = usize> + '_ {
        self.ops.iter().filter_map(|op| match op {
            Op::Variable(index) => Some(*index),
            _ => None,
        })
    }

    /// The value for the variables in `context` (a missing one reads as NaN).
    #[inline]
    pub fn eval(&self, context: &[f64]) -> f64 {
        if self.depth <= INLINE_DEPTH {
            self.run(context, &mut [0.0; INLINE_DEPTH])
        } else {
            self.run(context, &mut vec![0.0; self.depth])
        }
    }

    fn run(&self, context: &[f64], stack: &mut [f64]) -> f64 {
        let mut top = 0;
        for &op in &self.ops {
            let arity = op.arity();
            top -= arity;
            let value = op.apply(&stack[top..top + arity], context);
            stack[top] = value;
            top += 1;
        }
        stack[0]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn constants_fold_as_they_arrive() {
        let mut program = Program::default();
        program.push(Op::Constant(2.0));
        program.push(Op::Constant(3.0));
        program.push(Op::Power);
        assert_eq!(program.as_constant(), Some(8.0));
        program.push(Op::Variable(0));
        program.push(Op::Multiply);
        assert_eq!(program.as_constant(), None);
        assert_eq!(program.ops.len(), 3);
        assert_eq!(program.eval(&[0.5]), 4.0);
        assert_eq!(program.variables().collect::<Vec<_>>(), [0]);
    }

    #[test]
    fn deep_programs_use_the_heap() {
        let mut program = Program::default();
        for _ in 0..100 {
            program.push(Op::Variable(0));
        }
        for _ in 0..99 {
            program.push(Op::Power);
        }
        assert_eq!(program.depth, 100);
        assert_eq!(program.eval(&[1.0]), 1.0);
        assert!(program.eval(&[]).is_nan());
    }
}
