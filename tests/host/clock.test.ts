import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { StepClock } from '../../src/host/clock.ts';

describe('StepClock', () => {
  it('runs one step per dt of wall time at speed 1', () => {
    const c = new StepClock(0.001, 0.05);
    expect(c.due(10, 1)).toBe(0);
    expect(c.due(10.004, 1)).toBe(4);
    expect(c.due(10.0045, 1)).toBe(0);
    expect(c.due(10.0061, 1)).toBe(2);
  });

  it('scales with speed', () => {
    const c = new StepClock(0.001, 0.05);
    c.due(0, 0.5);
    expect(c.due(0.01, 0.5)).toBe(5);
    expect(c.due(0.02, 2)).toBe(20);
  });

  it('caps a tick at the catch-up limit and drops the rest', () => {
    const c = new StepClock(0.001, 0.05);
    c.due(0, 1);
    expect(c.maxSteps).toBe(50);
    expect(c.due(3, 1)).toBe(50);
    expect(c.stats().dropped).toBeCloseTo(2.95, 9);
    expect(c.due(3.001, 1)).toBe(1);
  });

  it('does not owe time across a hold or a clock going back', () => {
    const c = new StepClock(0.002, 0.1);
    c.due(1, 1);
    c.hold();
    expect(c.due(5, 1)).toBe(0);
    expect(c.due(5.004, 1)).toBe(2);
    expect(c.due(4, 1)).toBe(0);
  });

  it('keeps simulated time within one step of wall time below the limit', () => {
    fc.assert(
      fc.property(fc.array(fc.double({ min: 0, max: 0.02, noNaN: true }), { maxLength: 200 }), (gaps) => {
        const dt = 1 / 600;
        const c = new StepClock(dt, 0.05);
        let now = 0;
        let steps = 0;
        c.due(now, 1);
        for (const g of gaps) {
          now += g;
          steps += c.due(now, 1);
        }
        expect(steps * dt).toBeLessThanOrEqual(now + 1e-9);
        expect(now - steps * dt).toBeLessThan(dt + 1e-9);
        expect(c.stats().dropped).toBe(0);
      }),
    );
  });

  it('rejects a limit below one step', () => {
    expect(() => new StepClock(0.01, 0.001)).toThrow();
  });
});
