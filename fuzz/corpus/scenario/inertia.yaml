airframe: {inertia_kgm2: [[1, 2, 0], [2, 1, 0], [0, 0, 1]], limits: {enabled: yes, thrust_min_n: 0}}
