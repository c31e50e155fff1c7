//! Where each quantity sits in the state vector.
//!
//! One layout serves every model: the drive first, then one `(θ, ω)` block per pendulum, then
//! the acceleration in the jerk model,
//!
//! ```text
//! q = [x, v, θ_1, ω_1, …, θ_M, ω_M, (a)]        n = 2 + 2M (+1)
//! ```
//!
//! With `M = 1` it is the paper's `[x, v, θ, ω, (a)]` index for index
//! ([`crate::crane::model::X`] … [`crate::crane::model::ACC`]). The double pendulum
//! ([`crate::crane::double_pendulum`]) has `M = 2`: the hook, then the payload. A robust
//! plan (`[robust]`) has one block per model rope length, the nominal first; the others are
//! not held at rest at arrival ([`StateLayout::free_at_arrival`]) but inside the residual
//! swing (`planner::lp::formulation`).

use crate::crane::model::{ModelKind, OMEGA, THETA, V, X};

/// A set of state components (indices below [`Components::CAPACITY`]), as a bit mask.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Components(u64);

impl Components {
    /// The largest index a set can hold, plus one. A state has at most `2 + 2 M + 1`
    /// components, `M ≤ 13` blocks (the robust plan's lengths).
    pub const CAPACITY: usize = 64;

    /// No component.
    pub fn none() -> Self {
        Components(0)
    }

    /// The components `range`.
    pub fn range(range: std::ops::Range<usize>) -> Self {
        range.fold(Self::none(), Self::with)
    }

    /// This set and component `i`.
    ///
    /// # Panics
    /// When `i` is not below [`Components::CAPACITY`].
    pub fn with(self, i: usize) -> Self {
        assert!(
            i < Self::CAPACITY,
            "component {i} beyond the set's capacity"
        );
        Components(self.0 | 1 << i)
    }

    /// Whether component `i` is in the set.
    pub fn contains(&self, i: usize) -> bool {
        i < Self::CAPACITY && self.0 >> i & 1 == 1
    }

    /// How many components the set holds.
    pub fn len(&self) -> usize {
        self.0.count_ones() as usize
    }

    /// Whether the set is empty.
    pub fn is_empty(&self) -> bool {
        self.0 == 0
    }
}

/// The indices of a state vector with `blocks` pendulum blocks.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct StateLayout {
    /// Acceleration-driven (input `a`) or jerk-driven (input `j`, `a` a state).
    pub kind: ModelKind,
    /// Number of `(θ, ω)` blocks, at least 1.
    pub blocks: usize,
    /// How many of the blocks, the last ones, are not held at rest at arrival (the robust
    /// model lengths besides the nominal); 0 for every other model.
    pub free_blocks: usize,
    /// Whether the position is free at arrival (a velocity target: the move ends at a speed,
    /// wherever that is).
    pub free_position: bool,
}

impl StateLayout {
    /// The paper's single pendulum.
    pub fn single(kind: ModelKind) -> Self {
        StateLayout {
            kind,
            blocks: 1,
            free_blocks: 0,
            free_position: false,
        }
    }

    /// `blocks ≥ 1` pendulum blocks.
    ///
    /// # Panics
    /// When `blocks` is 0: every crane has a pendulum.
    pub fn new(kind: ModelKind, blocks: usize) -> Self {
        assert!(
            blocks >= 1,
            "a state layout needs at least one pendulum block"
        );
        StateLayout {
            kind,
            blocks,
            free_blocks: 0,
            free_position: false,
        }
    }

    /// `blocks ≥ 1` uncoupled blocks of one pendulum at several rope lengths, the nominal
    /// first: every block after the first is free at arrival.
    pub fn robust(kind: ModelKind, blocks: usize) -> Self {
        StateLayout {
            free_blocks: blocks - 1,
            ..Self::new(kind, blocks)
        }
    }

    /// The state components not held at the target at arrival: the position for a velocity
    /// target ([`StateLayout::free_position`]) and the angles and rates of the last
    /// [`StateLayout::free_blocks`] blocks (empty for every model but the robust one).
    pub fn free_at_arrival(&self) -> Components {
        let first = self.blocks - self.free_blocks;
        let blocks = Components::range(THETA + 2 * first..THETA + 2 * self.blocks);
        match self.free_position {
            true => blocks.with(X),
            false => blocks,
        }
    }

    /// The trolley position `x` (m).
    pub fn position(&self) -> usize {
        X
    }

    /// The trolley velocity `v` (m/s).
    pub fn velocity(&self) -> usize {
        V
    }

    /// The angle `θ` (rad) of block `block` (from 0).
    pub fn swing(&self, block: usize) -> usize {
        debug_assert!(block < self.blocks);
        THETA + 2 * block
    }

    /// The angular rate `ω = θ'` (rad/s) of block `block` (from 0).
    pub fn rate(&self, block: usize) -> usize {
        debug_assert!(block < self.blocks);
        OMEGA + 2 * block
    }

    /// The trolley acceleration `a` (m/s²): a state in the jerk model only.
    pub fn acceleration(&self) -> Option<usize> {
        match self.kind {
            ModelKind::Acceleration => None,
            ModelKind::Jerk => Some(THETA + 2 * self.blocks),
        }
    }

    /// The number of states `n`.
    pub fn dim(&self) -> usize {
        THETA + 2 * self.blocks + usize::from(self.kind == ModelKind::Jerk)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::crane::model::ACC;

    #[test]
    fn one_block_is_the_papers_state_index_for_index() {
        for kind in [ModelKind::Acceleration, ModelKind::Jerk] {
            let layout = StateLayout::single(kind);
            assert_eq!(layout.dim(), kind.state_dim());
            assert_eq!((layout.position(), layout.velocity()), (X, V));
            assert_eq!((layout.swing(0), layout.rate(0)), (THETA, OMEGA));
        }
        assert_eq!(
            StateLayout::single(ModelKind::Jerk).acceleration(),
            Some(ACC)
        );
        assert_eq!(
            StateLayout::single(ModelKind::Acceleration).acceleration(),
            None
        );
    }

    #[test]
    fn every_index_of_a_layout_is_used_once() {
        for kind in [ModelKind::Acceleration, ModelKind::Jerk] {
            for blocks in 1..=5 {
                let layout = StateLayout::new(kind, blocks);
                let mut indices = vec![layout.position(), layout.velocity()];
                for b in 0..blocks {
                    indices.extend([layout.swing(b), layout.rate(b)]);
                }
                indices.extend(layout.acceleration());
                indices.sort_unstable();
                assert_eq!(indices, (0..layout.dim()).collect::<Vec<_>>(), "{layout:?}");
            }
        }
    }
}
