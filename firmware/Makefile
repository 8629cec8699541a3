# The fixed-point modular learner in C (issue 16): host harness, AVR firmware
# for the ATmega328P at 16 MHz, and the simavr runner. Outputs in $(BUILD).
#   make host     build/harness_host       (gcc, -std=c99 -Wall -Wextra -Werror -O2)
#   make san      build/harness_host_san   (the same under UBSan + ASan)
#   make avr      build/firmware.elf       (avr-gcc -mmcu=atmega328p -Os) + avr-size
#   make runner   build/simavr_runner      (links libsimavr)
#   make unit     build/test_helpers: the arithmetic helpers' host checks
#   make check    all of them, then replays TRACE (if given) on host and AVR
#   make clean
BUILD ?= build
CC ?= cc
AVR_CC ?= avr-gcc
AVR_SIZE ?= avr-size
MCU ?= atmega328p
F_CPU ?= 16000000UL
SL_STATES ?= 2

CFLAGS_HOST = -std=c99 -Wall -Wextra -Werror -O2 -DSL_STATES=$(SL_STATES)
CFLAGS_SAN = -std=c99 -Wall -Wextra -Werror -O1 -g -fno-omit-frame-pointer \
	-fsanitize=undefined,address -fno-sanitize-recover=all -DSL_STATES=$(SL_STATES)
CFLAGS_AVR = -std=c99 -Wall -Wextra -Werror -Os -mmcu=$(MCU) -DF_CPU=$(F_CPU) \
	-DSL_STATES=$(SL_STATES) -ffunction-sections -fdata-sections
LDFLAGS_AVR = -mmcu=$(MCU) -Wl,--gc-sections
CFLAGS_RUNNER = -std=gnu99 -Wall -Wextra -Werror -O2 -I/usr/include/simavr
LIBS_RUNNER = -lsimavr

LEARNER = swarm_learner.c swarm_learner.h swarm_tables.h swarm_codes.h
HOST_SRC = harness_host.c trace.c swarm_learner.c

.PHONY: all host san avr runner unit check clean
all: host avr runner

host: $(BUILD)/harness_host
san: $(BUILD)/harness_host_san
avr: $(BUILD)/firmware.elf
runner: $(BUILD)/simavr_runner

$(BUILD):
	mkdir -p $(BUILD)

$(BUILD)/harness_host: $(HOST_SRC) $(LEARNER) trace.h | $(BUILD)
	$(CC) $(CFLAGS_HOST) -o $@ $(HOST_SRC)

$(BUILD)/harness_host_san: $(HOST_SRC) $(LEARNER) trace.h | $(BUILD)
	$(CC) $(CFLAGS_SAN) -o $@ $(HOST_SRC)

unit: $(BUILD)/test_helpers
	$(BUILD)/test_helpers

$(BUILD)/test_helpers: test_helpers.c $(LEARNER) | $(BUILD)
	$(CC) $(CFLAGS_HOST) -o $@ test_helpers.c swarm_learner.c

$(BUILD)/firmware.elf: firmware_avr.c protocol.h $(LEARNER) | $(BUILD)
	$(AVR_CC) $(CFLAGS_AVR) $(LDFLAGS_AVR) -o $@ firmware_avr.c swarm_learner.c
	$(AVR_SIZE) -A $@ > $(BUILD)/firmware.size
	$(AVR_SIZE) -B $@

$(BUILD)/simavr_runner: simavr_runner.c trace.c trace.h protocol.h swarm_learner.h | $(BUILD)
	$(CC) $(CFLAGS_RUNNER) -o $@ simavr_runner.c trace.c $(LIBS_RUNNER)

check: unit host san avr runner
	@if [ -n "$(TRACE)" ]; then \
	  $(BUILD)/harness_host < $(TRACE) > $(BUILD)/host.out && \
	  $(BUILD)/simavr_runner $(BUILD)/firmware.elf < $(TRACE) > $(BUILD)/avr.out && \
	  cmp $(BUILD)/host.out $(BUILD)/avr.out && echo "host = AVR on $(TRACE)"; \
	fi

clean:
	rm -rf $(BUILD)
