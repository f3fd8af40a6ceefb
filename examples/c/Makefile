# Builds the C examples against libsrt. From the repository root:
#   cargo build --release -p srt-capi && make -C examples/c
# then run ./examples/c/seed out.png (SRT_HEADLESS=1 for no window).
TARGET ?= ../../target/release
CFLAGS ?= -O2 -Wall -Wextra -pedantic -std=c89
CPPFLAGS += -I../../crates/srt-capi/include
LDLIBS += $(TARGET)/libsrt.a -lpthread -ldl -lm

PROGRAMS = seed demo errors many_scenes hostile

all: $(PROGRAMS)

%: %.c ../../crates/srt-capi/include/srt.h
	$(CC) $(CPPFLAGS) $(CFLAGS) -o $@ $< $(LDLIBS)

clean:
	rm -f $(PROGRAMS)

.PHONY: all clean
