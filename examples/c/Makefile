# Builds the C examples against libsrt. From the repository root:
#   cargo build --release -p srt-capi && make -C examples/c
# then run ./examples/c/seed out.png (SRT_HEADLESS=1 for no window). The library is looked
# for in $(CARGO_TARGET_DIR)/release when that is set (an absolute path), as cargo puts it.
TARGET ?= $(or $(CARGO_TARGET_DIR),../../target)/release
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
