//! Building the syntax tree of the stamped domain: names, variables, atoms and calls, with no
//! span (they are written by MTP, not read).

use crate::syntax::ast::*;

pub(super) fn name(s: &str) -> Name {
    Name {
        name: s.to_string(),
        span: Span::default(),
    }
}
pub(super) fn var(s: &str) -> Var {
    Var {
        name: s.to_string(),
        span: Span::default(),
    }
}
pub(super) fn tvar(s: &str) -> TermAst {
    TermAst::Var(var(s))
}
pub(super) fn num(v: f64) -> TermAst {
    TermAst::Num {
        value: v,
        span: Span::default(),
    }
}
pub(super) fn atom(pred: &str, args: Vec<TermAst>) -> Atom {
    Atom::Pred(PredAtom {
        pred: name(pred),
        args,
        span: Span::default(),
    })
}
pub(super) fn call(op: Builtin, args: Vec<TermAst>) -> Call {
    Call {
        fun: FunName::Builtin {
            op,
            span: Span::default(),
        },
        args,
        span: Span::default(),
    }
}
pub(super) fn assign(v: &str, value: TermAst) -> ExprAst {
    ExprAst::Assign {
        var: var(v),
        value,
        span: Span::default(),
    }
}
pub(super) fn conj(items: Vec<ExprAst>) -> ExprAst {
    ExprAst::And {
        items,
        span: Span::default(),
    }
}
