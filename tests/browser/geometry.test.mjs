// obstaclePolygonAt (web/geometry.js): an obstacle's outline at time t, static and moving
// (keyframes [t, dx, dy, dtheta], repeat once | loop | ping-pong, pivot default the area
// centroid), as the scenario format defines it.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { createRequire } from 'node:module';

const require = createRequire(import.meta.url);
const G = require(process.env.FREEWAY_WEB_DIR + '/geometry.js');

const close = (got, want, tol = 1e-12) => {
  assert.equal(got.length, want.length);
  got.forEach((p, i) => {
    assert.ok(Math.abs(p[0] - want[i][0]) <= tol && Math.abs(p[1] - want[i][1]) <= tol,
      `vertex ${i}: got ${p}, want ${want[i]}`);
  });
};

const square = { polygon: [[0, 0], [2, 0], [2, 2], [0, 2]] };

test('a static obstacle is its file polygon at every time', () => {
  close(G.obstaclePolygonAt(square, 0), square.polygon);
  close(G.obstaclePolygonAt(square, 12.5), square.polygon);
  close(G.obstaclePolygonAt({ rect: [1, 2, 3, 4] }, 3), [[1, 2], [4, 2], [4, 6], [1, 6]]);
});

test('translation is linear between keyframes and holds after the last (once)', () => {
  const o = { ...square, motion: { keyframes: [[0, 0, 0, 0], [2, 4, -2, 0]], repeat: 'once' } };
  close(G.obstaclePolygonAt(o, 1), [[2, -1], [4, -1], [4, 1], [2, 1]]);
  close(G.obstaclePolygonAt(o, 2), [[4, -2], [6, -2], [6, 0], [4, 0]]);
  close(G.obstaclePolygonAt(o, 10), [[4, -2], [6, -2], [6, 0], [4, 0]]);
  close(G.obstaclePolygonAt(o, -1), square.polygon);
});

test('a first keyframe after 0 starts from the file pose', () => {
  const o = { ...square, motion: { keyframes: [[2, 2, 0, 0]] } };
  close(G.obstaclePolygonAt(o, 1), [[1, 0], [3, 0], [3, 2], [1, 2]]);
});

test('rotation is about the area centroid by default, then the translation', () => {
  const o = { ...square, motion: { keyframes: [[0, 0, 0, 0], [1, 1, 0, Math.PI / 2]] } };
  // The centroid (1, 1): a quarter turn maps (0, 0) to (2, 0); then x + 1.
  close(G.obstaclePolygonAt(o, 1), [[3, 0], [3, 2], [1, 2], [1, 0]]);
  const half = G.obstaclePolygonAt(o, 0.5);  // an eighth turn, x + 0.5
  const r = Math.SQRT2;
  close(half, [[1.5, 1 - r], [1.5 + r, 1], [1.5, 1 + r], [1.5 - r, 1]]);
});

test('an explicit pivot', () => {
  const o = { ...square, motion: { keyframes: [[0, 0, 0, 0], [1, 0, 0, Math.PI]], pivot: [0, 0] } };
  close(G.obstaclePolygonAt(o, 1), [[0, 0], [-2, 0], [-2, -2], [0, -2]]);
});

test('loop starts again, ping-pong plays back', () => {
  const keys = [[0, 0, 0, 0], [2, 2, 0, 0]];
  const loop = { ...square, motion: { keyframes: keys, repeat: 'loop' } };
  const pingPong = { ...square, motion: { keyframes: keys, repeat: 'ping-pong' } };
  const shifted = (dx) => square.polygon.map(([x, y]) => [x + dx, y]);
  close(G.obstaclePolygonAt(loop, 3), shifted(1));
  close(G.obstaclePolygonAt(loop, 4.5), shifted(0.5));
  close(G.obstaclePolygonAt(pingPong, 3), shifted(1));
  close(G.obstaclePolygonAt(pingPong, 3.5), shifted(0.5));
  close(G.obstaclePolygonAt(pingPong, 4.5), shifted(0.5));
  close(G.obstaclePolygonAt(pingPong, 2), shifted(2));
});
