// The tension of a path force (a Ligament or PathSpring on its GeometryPath), which the path's unit-tension
// forces carry onto the bodies as a muscle's (GeometryPath::produceForces):
// - Ligament (opensim-core OpenSim/Simulation/Model/Ligament.cpp, getTension): 0 while the path is no longer
//   than its resting length L0, else pcsa_force * force_length_curve(L / L0);
// - PathSpring (OpenSim/Simulation/Model/PathSpring.cpp, getTension): stiffness * stretch * (1 + dissipation *
//   Ldot), stretch = L - L0 where positive (else 0), Ldot the path's lengthening speed.
import { compileFunction } from '../function/compile.ts';
import type { ScalarFunction } from '../function/scalarFunction.ts';
import type { PathForce } from '../schema.ts';

/** A path force's tension law, ready to evaluate. */
export interface PathForceLaw {
  readonly kind: PathForce['kind'];
  readonly restingLength: number;
  /** Ligament: pcsa_force; PathSpring: stiffness. */
  readonly scale: number;
  /** PathSpring's dissipation (s/m); 0 for a Ligament. */
  readonly dissipation: number;
  /** The Ligament's force-length curve; null for a PathSpring. */
  readonly curve: ScalarFunction | null;
}

export function pathForceLaw(f: PathForce): PathForceLaw {
  return f.kind === 'Ligament'
    ? {
        kind: f.kind,
        restingLength: f.restingLength,
        scale: f.pcsaForce,
        dissipation: 0,
        curve: compileFunction(f.forceLengthCurve),
      }
    : {
        kind: f.kind,
        restingLength: f.restingLength,
        scale: f.stiffness,
        dissipation: f.dissipation,
        curve: null,
      };
}

/** The tension (N) at path length L (m) and lengthening speed Ldot (m/s; a Ligament does not read it). */
export function pathForceTension(law: PathForceLaw, length: number, speed: number): number {
  if (law.curve !== null) {
    if (length <= law.restingLength) return 0;
    return law.curve.value(length / law.restingLength) * law.scale;
  }
  const stretch = length > law.restingLength ? length - law.restingLength : 0;
  return law.scale * stretch * (1 + law.dissipation * speed);
}
