//! The Hough threshold (§3.4) applied before the extraction.

use perch_hdl::Params;

/// ratio × maximum combined vote, or the floor when that is smaller (a small
/// maximum means there is no bar worth extracting).
pub fn hough_threshold(params: &Params, max_vote: u32) -> u32 {
    ((max_vote * params.hough_ratio_q8()) >> 8).max(params.extract.hough_floor)
}
