controller:
  preset: aggressive
  position: {kd: [1, 1, 0], switching: sat}
  attitude: {tbg_s: 100}
  desired: {upright_full: -1, upright_none: 1}
