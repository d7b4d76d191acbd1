// The About folder's text: what the app is and whose work it draws on (the licences ask for the credit).

export interface AboutEntry {
  readonly text: string;
  readonly link?: string;
}

export const ABOUT: readonly AboutEntry[] = [
  {
    text:
      'musclepose: a muscle-actuated 3D human in the browser. The 92 muscles of OpenSim gait2392 on a 13-body ' +
      'Rapier ragdoll, validated against OpenSim 4.6.',
  },
  {
    text:
      'Model: OpenSim gait2392 by Delp S.L., Loan J.P., Hoy M.G., Zajac F.E., Topp E.L., Rosen J.M., Thelen D.G., ' +
      'Anderson F.C., Seth A. (after Delp et al. 1990; Anderson & Pandy 1999, 2001; Yamaguchi & Zajac 1989), CC BY 3.0.',
    link: 'http://creativecommons.org/licenses/by/3.0/',
  },
  {
    text:
      'Bone geometry from the OpenSim models (gait2392: Delp et al. 1990; Anderson & Pandy 1999/2001; Thelen, Seth, ' +
      'Anderson, Delp), OpenSim / Stanford University, CC BY 3.0. Arms: OpenSim arm26 (The OpenSim Development ' +
      'Team: Reinbolt, Seth, Habib, Hamner, after Holzbaur et al. 2005), CC BY 3.0. Simplified for the web.',
    link: 'http://creativecommons.org/licenses/by/3.0/',
  },
  {
    text:
      'Muscles: Thelen 2003; Millard et al. 2013; De Groote et al. 2016. The idea: Tsikinas S. (2014), Simple Pose ' +
      'Controller for Muscle Actuated Characters, Utrecht University.',
  },
];
