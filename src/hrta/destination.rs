//! Skill categories, object kinds and where a skill sends its agent: paper 2's Table 2
//! (pick / place / handle × tool / part / container), extended by the categories a work
//! description also needs (walk, wait, screw, check).
//!
//! | category | tool | part | container | no object |
//! |---|---|---|---|---|
//! | pick   | container holding it | container holding it | the container | — |
//! | place  | its home container   | mounting location    | the container's initial position | — |
//! | handle | mounting location    | mounting location    | mounting location | mounting location |
//! | walk   | container holding it | container holding it | the container | mounting location |
//! | screw, check | mounting location | mounting location | mounting location | mounting location |
//! | wait   | stay | stay | stay | stay |

use serde::{Deserialize, Serialize};

/// What a skill does, as far as the simulation needs to know: it decides the destination
/// (with the object kind) and what is attached or detached when the skill completes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Category {
    /// Take an object (from its container, or a container itself).
    Pick,
    /// Put an object down: a part onto the car, a tool back home, a container back in place.
    Place,
    /// Work with an object at the mounting location (use a tool, position a part, move a
    /// held container there and couple it to the car).
    Handle,
    /// Only walk (to the container holding the object, or to the mounting location).
    Walk,
    /// Stay where one is for the skill's time (process time, drying, ...).
    Wait,
    /// Screw at the mounting location.
    Screw,
    /// Check (visually or by touch) at the mounting location.
    Check,
}

impl Category {
    /// The lowercase name used in files.
    pub fn name(self) -> &'static str {
        match self {
            Category::Pick => "pick",
            Category::Place => "place",
            Category::Handle => "handle",
            Category::Walk => "walk",
            Category::Wait => "wait",
            Category::Screw => "screw",
            Category::Check => "check",
        }
    }

    /// Every category, in table order.
    pub const ALL: [Category; 7] = [
        Category::Pick,
        Category::Place,
        Category::Handle,
        Category::Walk,
        Category::Wait,
        Category::Screw,
        Category::Check,
    ];
}

/// The kinds of objects a layout holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ObjectKind {
    /// A tool: one of its kind, taken and put back.
    Tool,
    /// A part: an unlimited supply in its container; placed parts stay on the car.
    Part,
    /// A container: holds tools, parts and smaller containers; can itself be carried.
    Container,
}

/// Where a skill's agent must go before the skill's time starts to run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Destination {
    /// Within reach of the container that holds the object now (searched recursively).
    HolderOf,
    /// Within reach of the object's home container (where a tool is put back).
    HomeOf,
    /// Within reach of the container that is the object, wherever it is now.
    Container,
    /// The container's initial position (where a carried container is put back).
    ContainerHome,
    /// The task's mounting location on the car.
    Mount,
    /// Where the agent stands when the skill starts.
    Here,
}

/// Paper 2's Table 2, extended: the destination of a skill of `category` on an object of
/// `kind` (`None` = the skill names no object). `Err` says why the combination is invalid.
pub fn destination(category: Category, kind: Option<ObjectKind>) -> Result<Destination, String> {
    use Category as C;
    use Destination as D;
    use ObjectKind as K;
    Ok(match (category, kind) {
        (C::Pick, Some(K::Tool | K::Part)) => D::HolderOf,
        (C::Pick, Some(K::Container)) => D::Container,
        (C::Place, Some(K::Tool)) => D::HomeOf,
        (C::Place, Some(K::Part)) => D::Mount,
        (C::Place, Some(K::Container)) => D::ContainerHome,
        (C::Pick | C::Place, None) => {
            return Err(format!(
                "a `{}` skill needs an `object` (a tool, part or container)",
                category.name()
            ));
        }
        (C::Handle | C::Screw | C::Check, _) => D::Mount,
        (C::Walk, Some(K::Tool | K::Part)) => D::HolderOf,
        (C::Walk, Some(K::Container)) => D::Container,
        (C::Walk, None) => D::Mount,
        (C::Wait, _) => D::Here,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_combination_is_decided() {
        let kinds = [
            None,
            Some(ObjectKind::Tool),
            Some(ObjectKind::Part),
            Some(ObjectKind::Container),
        ];
        for c in Category::ALL {
            for k in kinds {
                let r = destination(c, k);
                let needs_object = matches!(c, Category::Pick | Category::Place);
                assert_eq!(r.is_err(), needs_object && k.is_none(), "{c:?} {k:?}");
            }
        }
    }
}
