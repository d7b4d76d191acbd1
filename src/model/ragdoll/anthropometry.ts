// Segment parameters for splitting gait2392's head-arms-trunk body. Masses are % of body mass, lengths in m
// for de Leva's reference male (stature 1.741 m), centres of mass as a fraction of the segment length from its
// proximal (for the head: top) end, radii of gyration as a fraction of the segment length about the
// sagittal (antero-posterior, x), transverse (medio-lateral, z) and longitudinal (y) axes.
// Source: de Leva P (1996) Adjustments to Zatsiorsky-Seluyanov's segment inertia parameters, J Biomech 29(9):
// 1223-1230, Table 4 (males). Head: vertex to C7; trunk: C7 to mid hip joint centres; upper arm: shoulder to
// elbow joint centre; forearm: elbow to wrist joint centre; hand: wrist joint centre to 3rd metacarpale.

export interface Segment {
  readonly massPercent: number;
  readonly length: number;
  readonly com: number;
  readonly rSagittal: number;
  readonly rTransverse: number;
  readonly rLongitudinal: number;
}

/** de Leva 1996 Table 4 (male), head VERT-CERV. */
export const HEAD: Segment = {
  massPercent: 6.94,
  length: 0.2429,
  com: 0.5002,
  rSagittal: 0.303,
  rTransverse: 0.315,
  rLongitudinal: 0.261,
};
/** de Leva 1996 Table 4 (male), trunk CERV-MIDH. */
export const TRUNK: Segment = {
  massPercent: 43.46,
  length: 0.6033,
  com: 0.5138,
  rSagittal: 0.328,
  rTransverse: 0.306,
  rLongitudinal: 0.169,
};
/** de Leva 1996 Table 4 (male), upper arm SJC-EJC. */
export const UPPER_ARM: Segment = {
  massPercent: 2.71,
  length: 0.2817,
  com: 0.5772,
  rSagittal: 0.285,
  rTransverse: 0.269,
  rLongitudinal: 0.158,
};
/** de Leva 1996 Table 4 (male), forearm EJC-WJC. */
export const FOREARM: Segment = {
  massPercent: 1.62,
  length: 0.2689,
  com: 0.4574,
  rSagittal: 0.276,
  rTransverse: 0.265,
  rLongitudinal: 0.121,
};
/** de Leva 1996 Table 4 (male), hand WJC-MET3. */
export const HAND: Segment = {
  massPercent: 0.61,
  length: 0.0862,
  com: 0.79,
  rSagittal: 0.628,
  rTransverse: 0.513,
  rLongitudinal: 0.401,
};
/** de Leva 1996 Table 4 (male): thigh HJC-KJC and shank KJC-AJC (shank, 2nd definition), to scale to the model. */
export const THIGH_LENGTH = 0.4222;
export const SHANK_LENGTH = 0.4403;

/**
 * Shoulder (acromial) joint centre in gait2392's torso frame, from the OpenSim full-body models that put arms on
 * gait2392's torso (Hamner et al. 2010 running model; Rajagopal et al. 2016, IEEE TBME 63(10)): (0.003155,
 * 0.3715, +-0.17) m.
 */
export const SHOULDER_IN_TORSO = { x: 0.003155, y: 0.3715, z: 0.17 } as const;
