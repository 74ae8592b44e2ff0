// Writes a simulated IMU tumble record for the `calibrate imu --html` browser test: 18
// static orientations spread over the sphere (a Fibonacci lattice), 8 s each at 100 Hz with
// 2 s of rotation between them, from an accelerometer with scale factors, misalignment and
// bias (primer eq. 3.1: raw = T⁻¹ f + b, T lower triangular) and a gyro with a constant
// bias, plus white noise from a fixed-seed generator (the file is the same on every run).
//
//   node tools/browser/tumble_csv.mjs OUT.csv
import { writeFileSync } from 'node:fs';

const out = process.argv[2];
if (!out) {
  console.error('usage: node tumble_csv.mjs OUT.csv');
  process.exit(2);
}
const g = 9.80665;
// Calibrated = T (raw − b): raw = T⁻¹ f + b.
const T = [[1.002, 0, 0], [0.0015, 0.997, 0], [-0.001, 0.002, 1.004]];
const bias = [0.05, -0.03, 0.08];
const gyroBias = [2e-4, -1e-4, 3e-4];
// Forward substitution: x with T x = f.
const solve = (f) => {
  const x = [0, 0, 0];
  for (let i = 0; i < 3; i++) {
    let s = f[i];
    for (let j = 0; j < i; j++) s -= T[i][j] * x[j];
    x[i] = s / T[i][i];
  }
  return x;
};
// Deterministic normal samples: a 32-bit LCG through Box–Muller.
let state = 12345;
const uniform = () => {
  state = (Math.imul(state, 1664525) + 1013904223) >>> 0;
  return (state + 0.5) / 4294967296;
};
const normal = () => Math.sqrt(-2 * Math.log(uniform())) * Math.cos(2 * Math.PI * uniform());

const positions = 18, rateHz = 100, staticS = 8, moveS = 2;
const lines = ['t_s,gyr_x_rad_s,gyr_y_rad_s,gyr_z_rad_s,acc_x_m_s2,acc_y_m_s2,acc_z_m_s2'];
let k = 0;
for (let p = 0; p < positions; p++) {
  const z = 1 - (2 * (p + 0.5)) / positions;
  const az = p * 2.399963;
  const r = Math.sqrt(1 - z * z);
  const f = [g * r * Math.cos(az), g * r * Math.sin(az), g * z];
  const raw = solve(f).map((v, i) => v + bias[i]);
  for (let s = 0; s < (staticS + moveS) * rateHz; s++, k++) {
    const moving = s >= staticS * rateHz;
    const [sg, sa] = moving ? [0.5, 2.0] : [2e-5, 2e-3];
    const row = [(k / rateHz).toFixed(2)];
    for (let i = 0; i < 3; i++) row.push((gyroBias[i] + sg * normal()).toExponential(9));
    for (let i = 0; i < 3; i++) row.push((raw[i] + sa * normal()).toFixed(6));
    lines.push(row.join(','));
  }
}
writeFileSync(out, lines.join('\n') + '\n');
