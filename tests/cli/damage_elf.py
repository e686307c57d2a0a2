#!/usr/bin/env python3
"""damage_elf.py MODE IN OUT: writes OUT, a copy of the ELF64 little-endian shared library IN with
its dynamic section damaged as MODE says (docs/reliability.md, damaged plugins):
  header-zeroed   the PT_DYNAMIC program header zeroed (the library has no dynamic section)
  zeroed          the dynamic section's bytes zeroed (its first entry is DT_NULL: no tables)
  filled          the dynamic section's bytes set to 0xff (no entry is DT_NULL)
  strtab-outside  DT_STRTAB pointing past the end of the loaded image
Exits 2 with a message for a bad MODE or an input that is not ELF64 with a PT_DYNAMIC."""
import struct
import sys

PT_DYNAMIC, DT_STRTAB = 2, 5


def main():
    if len(sys.argv) != 4 or sys.argv[1] not in ("header-zeroed", "zeroed", "filled", "strtab-outside"):
        sys.stderr.write(__doc__)
        return 2
    mode, source, target = sys.argv[1:]
    data = bytearray(open(source, "rb").read())
    if data[:4] != b"\x7fELF" or data[4] != 2 or data[5] != 1:
        sys.stderr.write(f"damage_elf.py: {source} is not a little-endian ELF64 file\n")
        return 2
    phoff, = struct.unpack_from("<Q", data, 0x20)
    phentsize, phnum = struct.unpack_from("<HH", data, 0x36)
    for k in range(phnum):
        entry = phoff + k * phentsize
        p_type, = struct.unpack_from("<I", data, entry)
        if p_type != PT_DYNAMIC:
            continue
        offset, = struct.unpack_from("<Q", data, entry + 8)
        size, = struct.unpack_from("<Q", data, entry + 32)
        if mode == "header-zeroed":
            data[entry:entry + phentsize] = bytes(phentsize)
        elif mode in ("zeroed", "filled"):
            data[offset:offset + size] = (b"\x00" if mode == "zeroed" else b"\xff") * size
        else:
            for d in range(offset, offset + size, 16):
                tag, = struct.unpack_from("<q", data, d)
                if tag == DT_STRTAB:
                    struct.pack_into("<Q", data, d + 8, 1 << 40)
        open(target, "wb").write(data)
        return 0
    sys.stderr.write(f"damage_elf.py: {source} has no PT_DYNAMIC\n")
    return 2


if __name__ == "__main__":
    sys.exit(main())
