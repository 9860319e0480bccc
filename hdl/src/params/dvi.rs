//! The DVI output's facts (`video.dvi`): its timing, its pixel clock and
//! its frame buffer. The model's link (`perch_sim::model::dvi`) and the
//! chip's `DviOut` both read them from here.

use super::Params;

/// The pixel clock the board's PLL makes for the DVI output: 25 MHz, within
/// what monitors take for VESA's 25.175 MHz.
pub const DVI_PIXEL_HZ: u32 = 25_000_000;

/// The serializer's clock: five pixel clocks, two bits each (DDR).
pub const DVI_SERIAL_HZ: u32 = 5 * DVI_PIXEL_HZ;

/// Frames the buffer holds: the one the camera writes, the latest whole
/// one, and the one the monitor is reading (a monitor frame is shorter than
/// a camera frame, so the reader never holds one that the writer needs).
pub const DVI_BUFFERS: usize = 3;

/// A video mode's timing: pixels per line and lines per frame, each as
/// active, front porch, sync and back porch.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct VideoTiming {
    pub h_active: usize,
    pub h_front: usize,
    pub h_sync: usize,
    pub h_back: usize,
    pub v_active: usize,
    pub v_front: usize,
    pub v_sync: usize,
    pub v_back: usize,
    /// The syncs are low during their pulse.
    pub sync_low: bool,
}

/// VESA's 640x480 at 60 Hz (DMT 0x04): 800 pixel clocks a line, 525 lines,
/// both syncs negative; 25.175 MHz nominal, 25 MHz within what monitors take.
pub const VGA_640X480_60: VideoTiming = VideoTiming {
    h_active: 640,
    h_front: 16,
    h_sync: 96,
    h_back: 48,
    v_active: 480,
    v_front: 10,
    v_sync: 2,
    v_back: 33,
    sync_low: true,
};

impl VideoTiming {
    pub fn h_total(&self) -> usize {
        self.h_active + self.h_front + self.h_sync + self.h_back
    }

    pub fn v_total(&self) -> usize {
        self.v_active + self.v_front + self.v_sync + self.v_back
    }

    /// At pixel `x` of line `y` (from the first active pixel): whether it is
    /// active, and the HSYNC and VSYNC levels on the wire. VSYNC's edges
    /// fall on HSYNC's leading edge (CEA-861's rule for progressive modes,
    /// which cocotbext-dvi's receiver holds the link to): its pulse runs
    /// from the first pulse line's HSYNC to the first line after it's.
    pub fn at(&self, x: usize, y: usize) -> (bool, bool, bool) {
        let de = x < self.h_active && y < self.v_active;
        let h_from = self.h_active + self.h_front;
        let h_pulse = (h_from..h_from + self.h_sync).contains(&x);
        let v_from = (self.v_active + self.v_front) * self.h_total() + h_from;
        let v_pulse =
            (v_from..v_from + self.v_sync * self.h_total()).contains(&(y * self.h_total() + x));
        (de, h_pulse != self.sync_low, v_pulse != self.sync_low)
    }
}

impl Params {
    /// The DVI output's timing: VESA 640x480 at 60 Hz for the camera's
    /// 640x480 frame; a smaller frame (the reduced chips of the tests) is
    /// sent at its own size with short porches, a mode for simulation that a
    /// monitor may refuse.
    pub fn dvi_timing(&self) -> VideoTiming {
        let (w, h) = (self.frame.width as usize, self.frame.height as usize);
        if (w, h) == (VGA_640X480_60.h_active, VGA_640X480_60.v_active) {
            return VGA_640X480_60;
        }
        VideoTiming {
            h_active: w,
            h_front: 2,
            h_sync: 4,
            h_back: 2,
            v_active: h,
            v_front: 1,
            v_sync: 1,
            v_back: 1,
            sync_low: true,
        }
    }

    /// Bits of the DVI frame buffer: one per 2x2 block of pixels (object or
    /// not: its top-left pixel's) for each of `DVI_BUFFERS` frames; one bit
    /// when `video.dvi` is off.
    pub fn dvi_buffer_bits(&self) -> usize {
        if self.video.dvi {
            DVI_BUFFERS * (self.frame.width / 2 * (self.frame.height / 2)) as usize
        } else {
            1
        }
    }
}
