//! Errors of the planner: products it cannot hold, bad queries, graphs too large to build.

use super::criteria::CriteriaError;
use thiserror::Error;

/// Why planning or enumeration failed.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum PlanError {
    /// The product has more components than the widest state type (512).
    #[error("the product has {components} components; the planner handles at most {max}")]
    TooManyComponents {
        /// Components in the product.
        components: usize,
        /// The limit.
        max: usize,
    },
    /// A `dangerous` criterion names a component the product does not have.
    #[error("criterion `{criterion}` names component `{name}`, which the product does not have")]
    UnknownComponent {
        /// The criterion's name.
        criterion: String,
        /// The name it gives.
        name: String,
    },
    /// The criteria file is invalid.
    #[error(transparent)]
    Criteria(#[from] CriteriaError),
    /// The query's state has a component placed without its bottom neighbours, or names a
    /// component the product does not have.
    #[error("invalid assembly state: {0}")]
    InvalidState(String),
    /// The query's availability names a component or kind the product does not have.
    #[error("invalid availability: {0}")]
    InvalidAvailability(String),
    /// Costs are so large that path costs would overflow.
    #[error("costs too large: the longest path would cost {0} units")]
    CostOverflow(u128),
    /// The enumeration method asked for does not apply to this product or these criteria.
    #[error("the {method} method {needs}")]
    MethodUnsuited {
        /// The method's name.
        method: &'static str,
        /// What it needs, and what to use instead.
        needs: &'static str,
    },
    /// The graph has more states than the limit set for building or drawing it.
    #[error("the state graph has more than {limit} states (found {found} so far); {hint}")]
    TooManyStates {
        /// The limit.
        limit: u64,
        /// States found before stopping.
        found: u64,
        /// What to do instead.
        hint: &'static str,
    },
}
