//! [`Sym`]: a handle into the thread's graph under construction, implementing [`Scalar`].

use super::graph::{Graph, Node, NodeId};
use super::simplify;
use crate::scalar::Scalar;
use std::cell::RefCell;
use std::ops::{Add, AddAssign, Div, Mul, MulAssign, Neg, Sub, SubAssign};

thread_local! {
    static GRAPH: RefCell<Option<Graph>> = const { RefCell::new(None) };
}

/// A symbolic real: a node of the graph being recorded on this thread (see [`record`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Sym(pub NodeId);

fn with_graph<R>(f: impl FnOnce(&mut Graph) -> R) -> R {
    GRAPH.with(|g| f(g.borrow_mut().as_mut().expect("Sym used outside symbolic::record")))
}

/// Records a computation on symbols: runs `body` with a fresh graph on this thread and returns the
/// graph with `body`'s result. `Sym`s must not escape `body`.
pub fn record<R>(body: impl FnOnce() -> R) -> (Graph, R) {
    GRAPH.with(|g| {
        let previous = g.borrow_mut().replace(Graph::new());
        assert!(previous.is_none(), "symbolic::record is not reentrant");
    });
    let result = body();
    let graph = GRAPH.with(|g| g.borrow_mut().take().expect("graph present"));
    (graph, result)
}

impl Sym {
    /// Element `index` of input argument `arg`.
    pub fn input(arg: u16, index: u32) -> Sym {
        Sym(with_graph(|g| g.intern(Node::Input { arg, index })))
    }
    /// Symbols for a whole input argument of `len` elements.
    pub fn inputs(arg: u16, len: usize) -> Vec<Sym> {
        (0..len).map(|i| Sym::input(arg, i as u32)).collect()
    }
}

impl Scalar for Sym {
    fn constant(value: f64) -> Self {
        Sym(with_graph(|g| g.constant(value)))
    }
    fn sin(self) -> Self {
        Sym(with_graph(|g| simplify::sin(g, self.0)))
    }
    fn cos(self) -> Self {
        Sym(with_graph(|g| simplify::cos(g, self.0)))
    }
    fn sqrt(self) -> Self {
        Sym(with_graph(|g| simplify::sqrt(g, self.0)))
    }
}

macro_rules! binary {
    ($Trait:ident, $method:ident, $Assign:ident, $assign:ident, $rule:path) => {
        impl $Trait for Sym {
            type Output = Sym;
            fn $method(self, o: Sym) -> Sym {
                Sym(with_graph(|g| $rule(g, self.0, o.0)))
            }
        }
        impl $Assign for Sym {
            fn $assign(&mut self, o: Sym) {
                *self = $Trait::$method(*self, o);
            }
        }
    };
}
binary!(Add, add, AddAssign, add_assign, simplify::add);
binary!(Sub, sub, SubAssign, sub_assign, simplify::sub);
binary!(Mul, mul, MulAssign, mul_assign, simplify::mul);

impl Div for Sym {
    type Output = Sym;
    fn div(self, o: Sym) -> Sym {
        Sym(with_graph(|g| simplify::div(g, self.0, o.0)))
    }
}

impl Neg for Sym {
    type Output = Sym;
    fn neg(self) -> Sym {
        Sym(with_graph(|g| simplify::neg(g, self.0)))
    }
}
