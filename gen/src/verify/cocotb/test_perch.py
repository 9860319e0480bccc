"""perch's cocotb testbench, written by `perch testbench --cocotb`.

The chip's outputs judged by bus models perch did not write, each as the
device on the other end of the wire would take them: cocotbext-i2c's target
records the camera's SCCB writes, cocotbext-uart's sink decodes the
telemetry at the configured baud (with a PC UART's stop-bit check, which the
sink leaves out), cocotbext-dvi's sink decodes the HDMI lanes. Each is
compared with the golden model's expectations in expect.json, and every
count is asserted. The Makefile runs each test in a simulation of its own,
from power-up.
"""

import json
from pathlib import Path

import cocotb
import cv2
from cocotb.triggers import ClockCycles, FallingEdge, RisingEdge, Timer
from cocotbext.dvi import DVISink
from cocotbext.dvi.tmds import TMDS
from cocotbext.i2c import I2cMemory
from cocotbext.uart import UartSink

HERE = Path(__file__).parent
EXPECT = json.loads((HERE / "expect.json").read_text())
# How often a test looks at what its bus model has received.
POLL_NS = 2_000


async def wait_for(done, deadline_ns):
    """Wait until done() (which may raise at the first difference) or until
    deadline_ns of simulated time."""
    waited = 0
    while not done() and waited < deadline_ns:
        await Timer(POLL_NS, "ns")
        waited += POLL_NS


class SccbLog(I2cMemory):
    """cocotbext-i2c's memory target, keeping every write in order: SCCB's
    three-phase write is I2C's write of a sub-address and one byte."""

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self.writes = []

    async def handle_write(self, data):
        if self.addr_ptr < 0:
            self.writes.append([self.ptr, data])
        await super().handle_write(data)


@cocotb.test()
async def test_sccb_writes(dut):
    """The camera's register table, written in order over SCCB, each once."""
    sccb = EXPECT["sccb"]
    target = SccbLog(
        sda=dut.cam_siod,
        sda_o=dut.sccb_sda_o,
        scl=dut.cam_sioc,
        scl_o=dut.sccb_scl_o,
        addr=sccb["address"],
        size=256,
    )
    want = sccb["writes"]

    def judge():
        got = target.writes
        assert len(got) <= len(want), f"{len(got)} SCCB writes, the model {len(want)}: {got}"
        for i, (g, w) in enumerate(zip(got, want)):
            assert g == w, (
                f"SCCB write {i}: register {g[0]:#04x} = {g[1]:#04x}, "
                f"the model {w[0]:#04x} = {w[1]:#04x}"
            )
        return len(got) == len(want)

    await wait_for(judge, EXPECT["end_ns"])
    # Time for one more write, which must not come.
    await Timer(sccb["settle_ns"], "ns")
    judge()
    assert len(target.writes) == len(want), (
        f"{len(target.writes)} SCCB writes, the model {len(want)}"
    )
    dut._log.info("SCCB: %d writes, each the model's", len(want))


async def stop_bits(line, bit_ns, errors):
    """A PC UART's framing check: from each start bit's falling edge, the
    line is sampled at the stop bit's nominal middle, 9.5 bits on."""
    while True:
        await FallingEdge(line)
        await Timer(round(9.5 * bit_ns * 1000), "ps")
        if not int(line.value):
            errors.append(cocotb.utils.get_sim_time("ns"))


@cocotb.test()
async def test_telemetry_bytes(dut):
    """The model's telemetry lines, byte for byte, with no framing error."""
    uart = EXPECT["uart"]
    sink = UartSink(dut.uart_tx, baud=uart["baud"], bits=8, stop_bits=1)
    bit_ns = 1e9 / uart["baud"]
    errors = []
    cocotb.start_soon(stop_bits(dut.uart_tx, bit_ns, errors))
    want = uart["bytes"]
    got = []
    compared = [0]

    def judge():
        assert not errors, f"framing error (stop bit low) at {errors[0]:.0f} ns, byte {len(got) + sink.count()}"
        got.extend(sink.read_nowait())
        assert len(got) <= len(want), f"{len(got)} telemetry bytes, the model {len(want)}"
        # Bytes the model cannot know (they depend on the chip's timing)
        # are counted, not compared.
        for i in range(compared[0], len(got)):
            w, known = want[i]
            assert not known or got[i] == w, f"telemetry byte {i}: {got[i]:#04x}, the model {w:#04x}"
        compared[0] = len(got)
        return len(got) == len(want)

    await wait_for(judge, EXPECT["end_ns"])
    # Two bytes' time more, for a byte the model does not send.
    await Timer(round(20 * bit_ns), "ns")
    judge()
    assert len(got) == len(want), f"{len(got)} telemetry bytes, the model {len(want)}"
    known = sum(1 for _, k in want if k)
    dut._log.info("telemetry: %d bytes, %d compared, no framing error", len(got), known)


class Lanes:
    """The HDMI connector's TMDS lanes as cocotbext-dvi's bus."""

    def __init__(self, dut):
        self.clk_p = dut.tmds_clk
        self.data_p = dut.tmds_data


def pixel_words(name):
    """A picture file as cocotbext-dvi's words, as its sink compares them
    (OpenCV's BGR order: blue in the low byte, lane 0's, then green, red)."""
    image = cv2.imread(str(HERE / name), cv2.IMREAD_COLOR)
    return [int(b) | int(g) << 8 | int(r) << 16 for row in image for b, g, r in row]


@cocotb.test()
async def test_dvi_pictures(dut):
    """Every whole monitor frame is the picture shown last or the next one,
    in order, and every picture is shown."""
    dvi = EXPECT["dvi"]
    # cocotbext-dvi's sink starts as if in the vertical sync pulse, so it is
    # plugged in during the first one (blue's symbol decoded by its TMDS).
    # (The pulse after VSYNC has been seen idle: at power-up the syncs'
    # registers hold 0.)
    tmds = TMDS()
    pulse = 0 if dvi["sync_low"] else 1
    idle_seen = False
    while True:
        await RisingEdge(dut.dvi_pix_clk)
        tmds.decode(int(dut.dvi_blue_symbol.value))
        if not tmds.de:
            if tmds.vsync != pulse:
                idle_seen = True
            elif idle_seen:
                break
    # A few pixel clocks on, the pins carry the pulse too (the serializer's
    # latency is under three; the pulse is at least a line).
    await ClockCycles(dut.dvi_pix_clk, 8)
    # The sink takes its frame size from an image; it compares none itself
    # (the pictures change), this test does.
    sink = DVISink(dut, Lanes(dut), image_file=str(HERE / dvi["pictures"][0]))
    sink.verification = False
    pictures = [pixel_words(p) for p in dvi["pictures"]]
    shown = [0] * len(pictures)
    state = {"at": 0, "judged": 0}

    def judge():
        frames = sink.rgb_out.frames
        while state["judged"] < len(frames):
            n = state["judged"]
            data = [int(v) for v in frames[n].data]
            at = state["at"]
            if at + 1 < len(pictures) and data == pictures[at + 1]:
                at += 1
            assert len(data) == len(pictures[at]), (
                f"monitor frame {n}: {len(data)} pixels, a picture has {len(pictures[at])}"
            )
            if data != pictures[at]:
                i = next(i for i, (d, w) in enumerate(zip(data, pictures[at])) if d != w)
                x, y = i % dvi["width"], i // dvi["width"]
                raise AssertionError(
                    f"monitor frame {n}: pixel ({x}, {y}) is {data[i]:06x}, picture {at} has "
                    f"{pictures[at][i]:06x} (blue low)"
                )
            state["at"] = at
            shown[at] += 1
            state["judged"] += 1
        return shown[-1] > 0

    await wait_for(judge, EXPECT["end_ns"])
    judge()
    missing = [i for i, s in enumerate(shown) if s == 0]
    assert not missing, f"pictures never shown: {missing} (shown per picture: {shown})"
    dut._log.info("DVI: %d monitor frames; shown per picture: %s", state["judged"], shown)
