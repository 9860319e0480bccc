//! The DVI output's serializer (`gen/src/verilog/dvi_phy.v`) in Icarus
//! with perch's ODDRX1F model: the four lanes read back as a receiver
//! would, the word boundary from the clock lane's 1111100000 (a symbol
//! starts where it falls), every lane's words equal to the symbols sent, at
//! one fixed latency; and its twin (blue's two bits per clock swapped) read
//! wrong.

use perch::verify::cosim::{build_and_run, Simulator};
use std::time::Duration;

const PHY: &str = include_str!("../src/verilog/dvi_phy.v");
const TB: &str = include_str!("verilog/dvi_phy_tb.v");

/// The symbols sent (blue, green, red per pixel clock) and each lane's
/// received words, from the testbench's printout.
fn run(phy: &str) -> (Vec<[u16; 3]>, [Vec<u16>; 4]) {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("phy.v"), phy).unwrap();
    std::fs::write(dir.path().join("tb.v"), TB).unwrap();
    std::fs::write(
        dir.path().join("models.v"),
        perch::verilog::xclk::models(false),
    )
    .unwrap();
    let (run, _) = build_and_run(
        Simulator::Icarus,
        dir.path(),
        "dvi_phy_tb",
        &["tb.v", "phy.v", "models.v"],
        false,
        Duration::from_secs(120),
        |_| {},
    )
    .unwrap();
    let mut sent = vec![];
    let mut bits: [Vec<u8>; 4] = Default::default();
    for line in run.stdout.lines() {
        if let Some(rest) = line.strip_prefix("SENT ") {
            let w: Vec<u16> = rest
                .split(' ')
                .skip(1)
                .map(|h| u16::from_str_radix(h, 16).unwrap())
                .collect();
            sent.push([w[0], w[1], w[2]]);
        } else if let Some(b) = line.strip_prefix("BITS ") {
            // Printed clock, red, green, blue.
            for (lane, c) in b.chars().rev().enumerate() {
                bits[lane].push((c == '1') as u8);
            }
        }
    }
    // Word boundaries: where the clock lane falls, and ten bits before the
    // first fall (the first symbol's start, hidden by the lane's low idle).
    let mut starts: Vec<usize> = (1..bits[3].len())
        .filter(|&i| bits[3][i - 1] == 1 && bits[3][i] == 0 && i + 10 <= bits[3].len())
        .collect();
    if let Some(&first) = starts.first() {
        if first >= 10 {
            starts.insert(0, first - 10);
        }
    }
    let word = |lane: &Vec<u8>, s: usize| (0..10).map(|j| (lane[s + j] as u16) << j).sum::<u16>();
    let words = std::array::from_fn(|lane| starts.iter().map(|&s| word(&bits[lane], s)).collect());
    (sent, words)
}

/// The one latency (in pixel clocks) at which every word of `lane` is the
/// symbol sent, if there is one.
fn latency(sent: &[[u16; 3]], received: &[u16], lane: usize) -> Option<usize> {
    (0..4).find(|&lag| {
        received.len() > 250
            && received
                .iter()
                .enumerate()
                .all(|(i, &w)| i < lag || sent.get(i - lag).is_none_or(|s| s[lane] == w))
    })
}

#[test]
fn every_lane_carries_the_symbols_sent_and_a_swapped_pair_does_not() {
    let (sent, words) = run(PHY);
    assert!(sent.len() >= 290, "{} symbols sent", sent.len());
    assert!(words[3].len() > 250 && words[3].iter().all(|&w| w == 0b11111_00000));
    let lags: Vec<Option<usize>> = (0..3).map(|l| latency(&sent, &words[l], l)).collect();
    // Each word is the symbols registered at the pixel clock that loads it.
    assert_eq!(lags, [Some(0); 3]);
    // The twin: blue's bits paired the other way round on the wire.
    let twin = PHY.replace(".D0(sh_b[0]), .D1(sh_b[1])", ".D0(sh_b[1]), .D1(sh_b[0])");
    assert_ne!(twin, PHY);
    let (sent, words) = run(&twin);
    assert_eq!(
        latency(&sent, &words[0], 0),
        None,
        "blue read right from a swapped pair"
    );
    assert_eq!(latency(&sent, &words[1], 1), lags[0], "green unchanged");
}
