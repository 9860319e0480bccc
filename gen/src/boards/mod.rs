//! Boards: their definitions (pins, clocks, part) as data from
//! `constraints/`, checked against a configuration (`board`), and the one
//! way from a board and a configuration to the chip (`design`).

pub mod board;
pub mod design;
