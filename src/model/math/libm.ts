// Deterministic elementary functions: the same bits on every JavaScript engine, so a pose URL replays
// bit for bit in the browser worker and the Node CLI. Math.sin/cos/exp/log/atan2/asin/acos/hypot are
// implementation-approximated by ECMAScript and do differ in the last bit between V8 versions (Chromium
// vs Node); these are pure TypeScript ports of fdlibm (see each file under libm/ for source and licence)
// using only + - * /, Math.sqrt (correctly rounded by IEEE-754), Math.abs/Math.floor (exact), comparisons
// and bit operations. JavaScript has no FMA or extended precision, so no engine can re-round them.
// On Node 20 (V8 11.3, itself running fdlibm) they return exactly Math.*'s bits; hypot excepted.

export { acos, asin } from './libm/asin.ts';
export { atan, atan2 } from './libm/atan.ts';
export { exp } from './libm/exp.ts';
export { hypot2, hypot3, hypot4 } from './libm/hypot.ts';
export { log } from './libm/log.ts';
export { cos, sin, sincosInto } from './libm/sincos.ts';
