# perch's cocotb testbench, written by `perch testbench --cocotb`.
# `make SIM=icarus` runs each test in a simulation of its own (the chip from
# power-up, as the model's timeline has it) and gathers their verdicts in
# results.xml; `make sim COCOTB_TEST_FILTER=NAME` runs one, cocotb's way.
SIM ?= icarus
TOPLEVEL_LANG = verilog
VERILOG_SOURCES = @SOURCES@
COCOTB_TOPLEVEL = @TOPLEVEL@
COCOTB_TEST_MODULES = @MODULE@
PERCH_TESTS = @TESTS@

.PHONY: each
each:
	@rm -f results.xml results_test_*.xml; status=0; \
	for t in $(PERCH_TESTS); do \
	  $(MAKE) --no-print-directory sim COCOTB_TEST_FILTER=$$t COCOTB_RESULTS_FILE=results_$$t.xml; \
	  test -f results_$$t.xml || { echo "$$t: no results (the simulation did not run)"; status=1; }; \
	done; \
	python3 -m cocotb_tools.combine_results -i 'results_test_.*\.xml' -o results.xml && \
	python3 -m cocotb_tools.check_results results.xml && exit $$status

include $(shell python3 -m cocotb_tools.config --makefiles)/Makefile.sim
# cocotb's `all` runs every test in one simulation; `each` is the default.
.DEFAULT_GOAL := each
