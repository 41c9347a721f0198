//! What Multi-Timeline Preprocessing refuses ([`MtpError`]: its [`MtpProblem`], at its place in
//! the domain) and what it cannot stamp ([`Warning`]: [`Unstamped`]).

use crate::syntax::Diagnostic;
use crate::syntax::ast::Span;
use std::fmt;

/// The code of a domain MTP cannot transform.
pub const CANNOT_TRANSFORM: &str = "aerie::mtp::cannot_transform";
/// The code of a domain that is already timed (grammar/mtp.md, "Already timed").
pub const ALREADY_TIMED: &str = "aerie::mtp::already_timed";

/// Something the transformation could not stamp (the output is made all the same).
#[derive(Clone, Debug, PartialEq)]
pub struct Warning {
    pub unstamped: Unstamped,
    pub span: Span,
}

impl fmt::Display for Warning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.unstamped)
    }
}

/// What of a timed operator MTP does not stamp (grammar/mtp.md, "Limits").
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum Unstamped {
    /// A timeline predicate read under `or`, `not`, `imply` or `forall`.
    #[error("`{operator}`: the read of `{predicate}` under or/not/imply/forall is not stamped")]
    HiddenRead { operator: String, predicate: String },
    /// A read through an axiom whose body mentions timeline predicates.
    #[error(
        "`{operator}`: `{axiom}` is an axiom over timeline predicates; what it reads is not stamped"
    )]
    AxiomRead { operator: String, axiom: String },
    /// An effect on a timeline whose key the head and the precondition do not bind (`in_forall`:
    /// only its `forall` does).
    #[error("`{operator}`: the effect on `{predicate}` is not stamped: {}", if *.in_forall {
        "its key is bound by the forall only"
    } else {
        "its key is bound neither by the head nor by the precondition"
    })]
    UnboundKey {
        operator: String,
        predicate: String,
        in_forall: bool,
    },
}

/// Why a domain cannot be transformed, and where.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{problem}")]
pub struct MtpError {
    pub problem: MtpProblem,
    pub span: Span,
}

/// What keeps MTP from transforming a domain.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum MtpProblem {
    /// A declaration `(:- (mtp-... ) nil)` that does not read.
    #[error("malformed MTP declaration `{declaration}`: {malformation}")]
    Malformed {
        declaration: String,
        malformation: Malformation,
    },
    /// A type declared exclusive that an operator changes (`operator`) or an axiom defines.
    #[error(
        "`{type_name}` is declared an exclusive resource type, which must be a fixed set of facts of the initial state, but {}",
        .operator.as_ref().map_or("an axiom defines it".to_string(), |o| format!("the operator `{o}` changes it"))
    )]
    ExclusiveChanges {
        type_name: String,
        operator: Option<String>,
    },
    /// A declared predicate that nothing of the domain mentions (a misspelt name).
    #[error(
        "`{predicate}` is declared {declared}, but no operator, method or axiom of the domain mentions it"
    )]
    Unmentioned {
        predicate: String,
        declared: DeclaredAs,
    },
    #[error("`{predicate}` is declared both a timeline and bookkeeping")]
    TimelineAndBookkeeping { predicate: String },
    /// The domain changes MTP's own time atoms: it is the output of `aerie mtp`.
    #[error(
        "the domain is already timed: it keeps MTP's own `{predicate}` atoms, as the output of `aerie mtp` does; plan it as it is, without --mtp"
    )]
    KeepsMtpAtoms { predicate: String },
    /// A predicate of the domain's own named with MTP's prefix.
    #[error("the predicate `{predicate}` uses the prefix `mtp-` that MTP keeps for its own atoms")]
    ReservedPrefix { predicate: String },
    /// A timed operator whose delete or add list is a variable.
    #[error(
        "timed operator `{operator}` has a variable {list} list `{var}`: MTP cannot see what it changes (make it an internal `!!` operator, or list its atoms)"
    )]
    VariableEffects {
        operator: String,
        list: EffectList,
        var: String,
    },
    /// Every timed operator already carries its start and duration (SHOP2's convention), as
    /// `operator` does.
    #[error(
        "the domain is already timed: every timed operator's step carries its own start and duration (SHOP2's convention: its last two arguments, whose sum the operator or the method calling it computes, as `{operator}` does); plan it as it is, without --mtp"
    )]
    Shop2Timed { operator: String },
}

/// What is wrong with a declaration ([`MtpProblem::Malformed`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
pub enum Malformation {
    #[error("its precondition must be nil")]
    NotNil,
    #[error("expected (mtp-timeline PREDICATE [KEY-ARGUMENTS])")]
    TimelineShape,
    #[error("the number of key arguments must be a whole number 0..64")]
    KeyCount,
    #[error("expected (mtp-exclusive TYPE...)")]
    NoTypes,
    #[error("expected (mtp-bookkeeping PREDICATE...)")]
    NoPredicates,
    #[error("expected type names (unary predicates)")]
    NotTypeNames,
    #[error("expected predicate names")]
    NotPredicateNames,
}

/// How a predicate is declared ([`MtpProblem::Unmentioned`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DeclaredAs {
    Timeline,
    Bookkeeping,
}

/// An operator's delete or add list ([`MtpProblem::VariableEffects`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EffectList {
    Delete,
    Add,
}

impl fmt::Display for DeclaredAs {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            DeclaredAs::Timeline => "a timeline",
            DeclaredAs::Bookkeeping => "bookkeeping",
        })
    }
}

impl fmt::Display for EffectList {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            EffectList::Delete => "delete",
            EffectList::Add => "add",
        })
    }
}

impl Warning {
    pub fn diagnostic(&self) -> Diagnostic {
        Diagnostic::warning("aerie::mtp::not_stamped", self.to_string())
            .with_label(self.span, "here")
            .with_help(
                "see grammar/mtp.md (limits); declare timelines with (:- (mtp-timeline P) nil)",
            )
    }
}

impl MtpError {
    /// [`ALREADY_TIMED`] for a domain that is already timed, else [`CANNOT_TRANSFORM`].
    pub fn code(&self) -> &'static str {
        match self.problem {
            MtpProblem::KeepsMtpAtoms { .. } | MtpProblem::Shop2Timed { .. } => ALREADY_TIMED,
            _ => CANNOT_TRANSFORM,
        }
    }

    pub fn diagnostic(&self) -> Diagnostic {
        Diagnostic::error(self.code(), self.to_string()).with_label(self.span, "here")
    }
}
