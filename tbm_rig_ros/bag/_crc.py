"""The CRC-32 (ISO-HDLC, zlib's) that MCAP puts on chunks and the summary.

zlib-ng's implementation (PCLMULQDQ/AVX where the CPU has them): 4.2 µs per 40 kB against 17.7 µs
for the standard library's zlib on this machine, same polynomial, same results
(`tests/bag/test_crc.py`). The recorder's chunk CRC and the reader's check both use it.
"""

from __future__ import annotations

from zlib_ng.zlib_ng import crc32

__all__ = ["crc32"]
