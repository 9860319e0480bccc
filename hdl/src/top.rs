//! `perch_top`: the whole chip.
//!
//! camera (PCLK domain) → capture → async FIFO → front half (system clock) →
//! extraction → yaw control → yaw select (with the receiver's manual yaw and
//! trigger) → PWM to the flight controller; status on LEDs; the video
//! overlay on the camera's clock draws each frame with the latest detection
//! and the binarizer's threshold (each handed over by a handshake synchronizer).
//!
//! Frame handling: tokens are taken from the capture FIFO only while the front
//! half is in its vote phase. A capture `END_BAD` (bad line, wrong line count,
//! lost token) aborts the frame in progress: the front half clears its banks,
//! the extraction is skipped and the yaw command is left as it was; the error
//! LED lights until a frame ends well (`END_OK`). A frame found to have extra
//! lines only after its last pixel has already been processed: its result
//! stands, and the LED reports it.
//!
//! Bring-up: the camera's reset and SCCB register table (`CameraSetup`) run
//! once after power-up; camera frames are dropped until they are done (up
//! to the first frame whose first pixel comes after). Each frame result goes
//! out as a telemetry line on `uart_tx`; the video carries VGA-style syncs.
//! XCLK is made in the board wrapper (the family's clock primitive).
//!
//! Reset (`reset_n`, synchronized) returns the system-clock side to its
//! power-up state: work in progress is aborted (banks cleared), the filter
//! and the controller emptied, the command back to T_stable, the LEDs off;
//! the rest of the interrupted frame is dropped and processing starts with
//! the next frame. The PWM keeps its period and the receiver capture runs
//! on (no pulse is cut short); the video keeps the last detection drawn.

use crate::camera_capture::{CameraCapture, KIND_END_BAD, KIND_END_OK, KIND_PIXEL};
use crate::camera_setup::CameraSetup;
use crate::extract::Extractor;
use crate::front_half::FrontHalf;
use crate::params::Params;
use crate::rc_pwm::{MicroTick, PulseCapture, PwmOut, YawSelect};
use crate::shape::ShapeCheck;
use crate::telemetry::Telemetry;
use crate::video_out::VideoOut;
use crate::yaw_control::YawControl;
use rust_hdl::prelude::*;

#[derive(LogicBlock)]
pub struct PerchTop {
    /// The board's system clock.
    pub clock: Signal<In, Clock>,
    /// Reset button, active low, asynchronous; synchronized inside.
    pub reset_n: Signal<In, Bit>,
    /// XCLK's clock primitive (in the board wrapper) is locked.
    pub xclk_locked: Signal<In, Bit>,
    pub cam_pclk: Signal<In, Clock>,
    pub cam_href: Signal<In, Bit>,
    pub cam_vsync: Signal<In, Bit>,
    pub cam_data: Signal<In, Bits<10>>,
    /// The camera's reset (active low) and power-down (held off).
    pub cam_reset_n: Signal<Out, Bit>,
    pub cam_pwdn: Signal<Out, Bit>,
    /// SCCB, open drain: pull SIOC / SIOD low (the wrapper drives 0 or Z).
    pub cam_sioc_low: Signal<Out, Bit>,
    pub cam_siod_low: Signal<Out, Bit>,
    /// Telemetry, one line per frame result.
    pub uart_tx: Signal<Out, Bit>,
    pub rc_yaw: Signal<In, Bit>,
    pub rc_trigger: Signal<In, Bit>,
    pub pwm_yaw: Signal<Out, Bit>,
    pub led_auto: Signal<Out, Bit>,
    pub led_found: Signal<Out, Bit>,
    pub led_error: Signal<Out, Bit>,
    /// The last result was refused: its threshold untrusted or its inner
    /// circle crowded (no bar, whatever was extracted).
    pub led_refused: Signal<Out, Bit>,
    /// The Fig. 3B video, on the camera's clock: `video.color_bits` per channel
    /// at the top of each byte.
    pub vid_r: Signal<Out, Bits<8>>,
    pub vid_g: Signal<Out, Bits<8>>,
    pub vid_b: Signal<Out, Bits<8>>,
    /// Data enable (the camera's HREF, delayed like the pixels).
    pub vid_de: Signal<Out, Bit>,
    pub vid_hsync: Signal<Out, Bit>,
    pub vid_vsync: Signal<Out, Bit>,
    /// With `video.dvi`: the DVI output's pixel clock (`DVI_PIXEL_HZ`, from
    /// the board's PLL) and its TMDS symbols (blue carries the syncs), for
    /// the board top's serializer; constant 0 without.
    pub dvi_clk: Signal<In, Clock>,
    pub tmds_blue: Signal<Out, Bits<10>>,
    pub tmds_green: Signal<Out, Bits<10>>,
    pub tmds_red: Signal<Out, Bits<10>>,

    pub setup: CameraSetup,
    pub telemetry: Telemetry,
    pub capture: CameraCapture,
    pub front: FrontHalf,
    pub extractor: Extractor,
    pub shape: ShapeCheck,
    pub yaw: YawControl,
    pub us_tick: MicroTick,
    pub pwm: PwmOut,
    pub rc_manual: PulseCapture,
    pub rc_trig: PulseCapture,
    pub select: YawSelect,
    /// The overlay on the camera's clock, with the handovers and the syncs.
    pub video: VideoOut,

    reset_sync1: DFF<Bit>,
    reset_sync2: DFF<Bit>,
    found_led: DFF<Bit>,
    refused_led: DFF<Bit>,
    error_led: DFF<Bit>,
    /// After a reset: the rest of the interrupted frame is taken from the
    /// capture FIFO and dropped, up to the next frame's first pixel.
    pub discarding: DFF<Bit>,
    /// The camera setup is done, a clock late: its state machine's compare
    /// stays out of the token path into the front half (timing).
    setup_done: DFF<Bit>,
    /// Tokens are being dropped (discarding, in reset or before the setup
    /// is done): the three registers' OR, registered from their next
    /// values, so that the pixel handshake into the front half starts at
    /// one register.
    dropping: DFFWithInit<Bit>,
    discarding_next: Signal<Local, Bit>,
    take: Signal<Local, Bit>,
    drop_token: Signal<Local, Bit>,
    kept: Signal<Local, Bit>,
    accepted: Signal<Local, Bit>,
    /// The extraction passed the whole-shape check, or the check is off.
    shape_ok: Signal<Local, Bit>,
    shape_check_on: Constant<Bit>,
    bad_frame: Signal<Local, Bit>,
    kind_pixel: Constant<Bits<2>>,
    kind_end_bad: Constant<Bits<2>>,
    kind_end_ok: Constant<Bits<2>>,
    power_down: Constant<Bit>,
}

impl PerchTop {
    pub fn new(p: &Params) -> PerchTop {
        PerchTop {
            clock: Default::default(),
            reset_n: Default::default(),
            xclk_locked: Default::default(),
            cam_pclk: Default::default(),
            cam_href: Default::default(),
            cam_vsync: Default::default(),
            cam_data: Default::default(),
            cam_reset_n: Default::default(),
            cam_pwdn: Default::default(),
            cam_sioc_low: Default::default(),
            cam_siod_low: Default::default(),
            uart_tx: Default::default(),
            rc_yaw: Default::default(),
            rc_trigger: Default::default(),
            pwm_yaw: Default::default(),
            led_auto: Default::default(),
            led_found: Default::default(),
            led_error: Default::default(),
            led_refused: Default::default(),
            vid_r: Default::default(),
            vid_g: Default::default(),
            vid_b: Default::default(),
            vid_de: Default::default(),
            vid_hsync: Default::default(),
            vid_vsync: Default::default(),
            dvi_clk: Default::default(),
            tmds_blue: Default::default(),
            tmds_green: Default::default(),
            tmds_red: Default::default(),
            setup: CameraSetup::new(p),
            telemetry: Telemetry::new(p),
            capture: CameraCapture::new(p),
            front: FrontHalf::new(p),
            extractor: Extractor::new(p),
            shape: ShapeCheck::new(p),
            yaw: YawControl::new(p),
            us_tick: MicroTick::new(p),
            pwm: PwmOut::new(p),
            rc_manual: PulseCapture::new(p),
            rc_trig: PulseCapture::new(p),
            select: YawSelect::new(p),
            video: VideoOut::new(p),
            reset_sync1: Default::default(),
            reset_sync2: Default::default(),
            found_led: Default::default(),
            refused_led: Default::default(),
            error_led: Default::default(),
            discarding: Default::default(),
            setup_done: Default::default(),
            dropping: DFFWithInit::new(true),
            discarding_next: Default::default(),
            drop_token: Default::default(),
            kept: Default::default(),
            accepted: Default::default(),
            shape_ok: Default::default(),
            shape_check_on: Constant::new(p.extract.shape_check),
            bad_frame: Default::default(),
            take: Default::default(),
            kind_pixel: Constant::new(KIND_PIXEL.to_bits()),
            kind_end_bad: Constant::new(KIND_END_BAD.to_bits()),
            kind_end_ok: Constant::new(KIND_END_OK.to_bits()),
            power_down: Constant::new(false),
        }
    }
}

impl Logic for PerchTop {
    #[hdl_gen]
    fn update(&mut self) {
        dff_setup!(
            self,
            clock,
            reset_sync1,
            reset_sync2,
            found_led,
            refused_led,
            error_led,
            discarding,
            setup_done,
            dropping
        );
        // Reset synchronizer: the button through two flops into the system clock domain.
        self.reset_sync1.d.next = !self.reset_n.val();
        self.reset_sync2.d.next = self.reset_sync1.q.val();

        self.capture.pclk.next = self.cam_pclk.val();
        self.capture.href.next = self.cam_href.val();
        self.capture.vsync.next = self.cam_vsync.val();
        self.capture.data.next = self.cam_data.val();
        self.capture.clock.next = self.clock.val();

        // The camera's reset and register table, once after power-up.
        self.setup.clock.next = self.clock.val();
        self.setup.us_tick.next = self.us_tick.tick.val();
        self.setup.xclk_locked.next = self.xclk_locked.val();
        self.cam_reset_n.next = self.setup.cam_reset_n.val();
        self.cam_pwdn.next = self.power_down.val();
        self.cam_sioc_low.next = self.setup.scl_low.val();
        self.cam_siod_low.next = self.setup.sda_low.val();

        // Tokens into the front half while it votes, at most one every other
        // clock; until the camera is set up and after a reset, tokens up to
        // the next frame's first pixel are dropped (during the reset too, so
        // the FIFO never overflows).
        self.setup_done.d.next = self.setup.done.val();
        self.drop_token.next = self.dropping.q.val()
            & !((self.capture.kind.val() == self.kind_pixel.val()) & self.capture.sof.val());
        self.take.next =
            self.capture.valid.val() & (self.front.ready.val() | self.drop_token.val());
        self.capture.take.next = self.take.val();
        self.discarding_next.next = self.discarding.q.val();
        if self.reset_sync2.q.val() | !self.setup_done.q.val() {
            self.discarding_next.next = true;
        } else if self.capture.valid.val() & !self.drop_token.val() {
            self.discarding_next.next = false;
        }
        self.discarding.d.next = self.discarding_next.val();
        self.dropping.d.next =
            self.discarding_next.val() | self.reset_sync1.q.val() | !self.setup.done.val();
        self.front.clock.next = self.clock.val();
        self.front.reset.next = self.reset_sync2.q.val();
        // A token taken and not dropped, and the capture's verdict in it.
        self.kept.next = self.take.val() & !self.drop_token.val();
        self.bad_frame.next =
            self.kept.val() & (self.capture.kind.val() == self.kind_end_bad.val());
        self.front.pix_valid.next =
            self.kept.val() & (self.capture.kind.val() == self.kind_pixel.val());
        self.front.pix_sof.next = self.capture.sof.val();
        self.front.pix_sol.next = self.capture.sol.val();
        self.front.pix_eof.next = self.capture.eof.val();
        self.front.pix_y.next = self.capture.y.val();
        self.front.abort.next = self.bad_frame.val();
        if self.bad_frame.val() {
            self.error_led.d.next = true;
        }
        if self.kept.val() & (self.capture.kind.val() == self.kind_end_ok.val()) {
            self.error_led.d.next = false;
        }

        // Extraction in the hold phase; an aborted frame is released unread.
        self.extractor.clock.next = self.clock.val();
        self.extractor.reset.next = self.reset_sync2.q.val();
        self.extractor.start.next = self.front.frame_done.val() & !self.front.frame_error.val();
        self.extractor.max_vote.next = self.front.max_vote.val();
        self.extractor.ext_data.next = self.front.ext_data.val();
        // Then the whole-shape check of its band; the port is the check's while it runs.
        self.shape.clock.next = self.clock.val();
        self.shape.reset.next = self.reset_sync2.q.val();
        self.shape.start.next = self.extractor.done.val();
        self.shape.found.next = self.extractor.found.val();
        self.shape.index_q.next = self.extractor.index_q.val();
        self.shape.rho_q.next = self.extractor.rho_q.val();
        self.shape.length.next = self.extractor.length.val();
        self.shape.ext_data.next = self.front.ext_data.val();
        self.front.ext_addr.next = self.extractor.ext_addr.val();
        self.front.ext_slice.next = self.extractor.ext_slice.val();
        self.front.ext_upper.next = self.extractor.ext_upper.val();
        if self.shape.busy.val() {
            self.front.ext_addr.next = self.shape.ext_addr.val();
            self.front.ext_slice.next = self.shape.ext_slice.val();
            self.front.ext_upper.next = self.shape.ext_upper.val();
        }
        // The banks are released (cleared, then voting resumes) once the
        // yaw control has answered the result: the next frame's tokens, its
        // END_OK among them (which turns the error LED off), wait until then.
        self.front.release_banks.next =
            self.yaw.done.val() | (self.front.frame_done.val() & self.front.frame_error.val());

        self.yaw.clock.next = self.clock.val();
        self.yaw.reset.next = self.reset_sync2.q.val();
        self.yaw.update.next = self.shape.done.val();
        // A bar counts only when it is bar-like and the frame was not refused
        // (its threshold untrusted, its inner circle crowded): the filter,
        // the LEDs, the overlay and the telemetry see `accepted`.
        self.shape_ok.next = self.shape.bar_like.val() | !self.shape_check_on.val();
        self.accepted.next =
            self.extractor.found.val() & self.shape_ok.val() & !self.front.refusal.val().any();
        self.yaw.found.next = self.accepted.val();
        self.yaw.index_q.next = self.extractor.index_q.val();
        if self.shape.done.val() {
            self.found_led.d.next = self.accepted.val();
            self.refused_led.d.next = self.front.refusal.val().any();
        }
        if self.reset_sync2.q.val() {
            self.found_led.d.next = false;
            self.refused_led.d.next = false;
            self.error_led.d.next = false;
        }

        // The receiver and the flight controller.
        self.us_tick.clock.next = self.clock.val();
        self.rc_manual.clock.next = self.clock.val();
        self.rc_manual.us_tick.next = self.us_tick.tick.val();
        self.rc_manual.pin.next = self.rc_yaw.val();
        self.rc_trig.clock.next = self.clock.val();
        self.rc_trig.us_tick.next = self.us_tick.tick.val();
        self.rc_trig.pin.next = self.rc_trigger.val();
        self.select.auto_width.next = self.yaw.pulse_us.val();
        self.select.manual_width.next = self.rc_manual.width_us.val();
        self.select.manual_valid.next = self.rc_manual.valid.val();
        self.select.trigger_width.next = self.rc_trig.width_us.val();
        self.select.trigger_valid.next = self.rc_trig.valid.val();
        self.pwm.clock.next = self.clock.val();
        self.pwm.us_tick.next = self.us_tick.tick.val();
        self.pwm.width_us.next = self.select.width_us.val();

        // The video overlay draws the latest detection, handed over once a frame.
        self.video.clock.next = self.clock.val();
        self.video.cam_pclk.next = self.cam_pclk.val();
        self.video.cam_href.next = self.cam_href.val();
        self.video.cam_vsync.next = self.cam_vsync.val();
        self.video.cam_data.next = self.cam_data.val();
        self.video.send.next = self.shape.done.val();
        self.video.found.next = self.accepted.val();
        self.video.index_q.next = self.extractor.index_q.val();
        self.video.rho_q.next = self.extractor.rho_q.val();
        self.video.threshold.next = self.front.threshold.val();
        self.vid_r.next = self.video.red.val();
        self.vid_g.next = self.video.green.val();
        self.vid_b.next = self.video.blue.val();
        self.vid_de.next = self.video.de.val();
        self.vid_hsync.next = self.video.hsync.val();
        self.vid_vsync.next = self.video.vsync.val();
        self.video.dvi_clk.next = self.dvi_clk.val();
        self.tmds_blue.next = self.video.tmds_blue.val();
        self.tmds_green.next = self.video.tmds_green.val();
        self.tmds_red.next = self.video.tmds_red.val();

        // Telemetry: the record of each frame result, as the yaw control answers.
        self.telemetry.clock.next = self.clock.val();
        self.telemetry.reset.next = self.reset_sync2.q.val();
        self.telemetry.send.next = self.yaw.done.val();
        self.telemetry.found.next = self.accepted.val();
        self.telemetry.refusal.next = self.front.refusal.val();
        self.telemetry.index_q.next = self.extractor.index_q.val();
        self.telemetry.rho_q.next = self.extractor.rho_q.val();
        self.telemetry.length.next = bit_cast::<12, 9>(self.extractor.length.val());
        self.telemetry.outcome.next = self.yaw.outcome.val();
        self.telemetry.pulse_us.next = self.yaw.pulse_us.val();
        self.telemetry.auto_mode.next = self.select.auto_mode.val();
        self.telemetry.camera_error.next = self.error_led.q.val();
        self.uart_tx.next = self.telemetry.tx.val();

        self.pwm_yaw.next = self.pwm.pin.val();
        self.led_auto.next = self.select.auto_mode.val();
        self.led_found.next = self.found_led.q.val();
        self.led_error.next = self.error_led.q.val();
        self.led_refused.next = self.refused_led.q.val();
    }
}
