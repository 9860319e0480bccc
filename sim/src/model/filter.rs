//! The low-pass filter (§3.5). Angles are Q8 degrees on the circle [0°, 180°).
//!
//! The window holds the last `window` found angles (the first found angle
//! fills it). A new angle further than `max_jump` from the window's mean is an
//! unbelievable jump: no rotation is commanded this frame. The angle joins the
//! window either way, so a real, lasting change is accepted once the window
//! has turned over. Otherwise the command is the mean of the window. A frame
//! with no bar commands no rotation and leaves the window as it is.

use perch_hdl::{Params, DEG_FRAC};

/// 180° in Q8 degrees.
pub const HALF_TURN_Q: i32 = 180 << DEG_FRAC;

/// What the filter makes of one frame's result.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FilterOutcome {
    /// No bar found: no rotation.
    NoBar,
    /// The angle jumped too far from the recent mean: no rotation.
    Jump,
    /// Rotate towards this (filtered) angle, Q8 degrees in [0, 180°).
    Command(i32),
}

/// The filter state (the hardware holds the same registers).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct LowPass {
    pub window: Vec<i32>,
    /// Next slot to overwrite (the oldest).
    pub next: usize,
    pub filled: bool,
}

/// `a − b` on the 180° circle, in [−90°, 90°).
pub fn wrap_diff(a: i32, b: i32) -> i32 {
    (a - b + HALF_TURN_Q / 2).rem_euclid(HALF_TURN_Q) - HALF_TURN_Q / 2
}

impl LowPass {
    pub fn new(params: &Params) -> LowPass {
        LowPass {
            window: vec![0; params.filter.window as usize],
            next: 0,
            filled: false,
        }
    }

    /// Mean of the window relative to `a` (floor division by the power-of-two window).
    pub fn mean_rel(&self, a: i32) -> i32 {
        let sum: i32 = self.window.iter().map(|&w| wrap_diff(w, a)).sum();
        sum >> self.window.len().trailing_zeros()
    }

    pub fn step(&mut self, params: &Params, theta_q: Option<i32>) -> FilterOutcome {
        let Some(a) = theta_q else {
            return FilterOutcome::NoBar;
        };
        if !self.filled {
            self.window.fill(a);
            self.filled = true;
            return FilterOutcome::Command(a);
        }
        let jump = self.mean_rel(a).abs() > params.max_jump_q8();
        self.window[self.next] = a;
        self.next = (self.next + 1) % self.window.len();
        if jump {
            FilterOutcome::Jump
        } else {
            FilterOutcome::Command((a + self.mean_rel(a)).rem_euclid(HALF_TURN_Q))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const D: i32 = 1 << DEG_FRAC;

    #[test]
    fn steady_angles_pass_and_average() {
        let p = Params::default();
        let mut f = LowPass::new(&p);
        assert_eq!(f.step(&p, Some(80 * D)), FilterOutcome::Command(80 * D));
        assert_eq!(f.step(&p, Some(84 * D)), FilterOutcome::Command(81 * D));
        assert_eq!(f.step(&p, None), FilterOutcome::NoBar);
        assert_eq!(f.step(&p, Some(84 * D)), FilterOutcome::Command(82 * D));
    }

    #[test]
    fn a_jump_commands_no_rotation_until_the_window_turns_over() {
        let p = Params::default();
        let mut f = LowPass::new(&p);
        f.step(&p, Some(90 * D));
        assert_eq!(f.step(&p, Some(130 * D)), FilterOutcome::Jump);
        assert_eq!(f.step(&p, Some(130 * D)), FilterOutcome::Jump); // mean 100: 30° away
        assert_eq!(f.step(&p, Some(130 * D)), FilterOutcome::Jump); // mean 110: 20° away
        assert_eq!(f.step(&p, Some(130 * D)), FilterOutcome::Command(130 * D)); // mean 120
    }

    #[test]
    fn the_mean_wraps_around_zero() {
        let p = Params::default();
        let mut f = LowPass::new(&p);
        f.step(&p, Some(178 * D));
        // 2° and 178° are 4° apart across 0°/180°; the mean of 178,178,178,2 is 179°.
        assert_eq!(f.step(&p, Some(2 * D)), FilterOutcome::Command(179 * D));
        assert_eq!(wrap_diff(2 * D, 178 * D), 4 * D);
        assert_eq!(wrap_diff(178 * D, 2 * D), -4 * D);
    }
}
