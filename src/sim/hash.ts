// A digest of simulation state for determinism checks: 64-bit FNV-1a over the IEEE-754 bytes of the arrays, so
// two states hash alike only if every double is bit-identical.

const FNV_OFFSET = 0xcbf29ce484222325n;
const FNV_PRIME = 0x100000001b3n;
const MASK = 0xffffffffffffffffn;

export function stateHash(arrays: readonly Float64Array[]): string {
  let h = FNV_OFFSET;
  for (const a of arrays) {
    const bytes = new Uint8Array(a.buffer, a.byteOffset, a.byteLength);
    for (let i = 0; i < bytes.length; i++) {
      h ^= BigInt(bytes[i]!);
      h = (h * FNV_PRIME) & MASK;
    }
  }
  return h.toString(16).padStart(16, '0');
}
