// Analytic test surfaces as flat arrays (meters, +Y up).

export interface Arrays {
  positions: number[];
  indices: number[];
}

/** A (n+1)² grid over [-half, half]² in xz, lifted by `height(x, z)`. */
export function heightField(n: number, half: number, height: (x: number, z: number) => number): Arrays {
  const positions: number[] = [];
  const indices: number[] = [];
  for (let j = 0; j <= n; j++) {
    for (let i = 0; i <= n; i++) {
      const x = -half + (2 * half * i) / n;
      const z = -half + (2 * half * j) / n;
      positions.push(x, height(x, z), z);
    }
  }
  const id = (i: number, j: number) => j * (n + 1) + i;
  for (let j = 0; j < n; j++) {
    for (let i = 0; i < n; i++) {
      indices.push(id(i, j), id(i, j + 1), id(i + 1, j), id(i + 1, j), id(i, j + 1), id(i + 1, j + 1));
    }
  }
  return { positions, indices };
}

const bowlHeight = (x: number, z: number) => 4 * (x * x + z * z);

/** A bowl y = a(x² + z²): every track ends at the bottom. */
export const bowl = (n = 40) => heightField(n, 0.1, bowlHeight);

/** A point just above the bowl at (x, z), so the closest surface point is below it. */
export const onBowl = (x: number, z: number): [number, number, number] => [x, bowlHeight(x, z) + 1e-4, z];

/** A plane falling toward +z with slope 0.5. */
export const slope = (n = 20) => heightField(n, 0.1, (_x, z) => -0.5 * z);
