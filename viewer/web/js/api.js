// The JSON API of `armkin serve` (docs/viewer.md). Every kinematic value the page shows comes
// from here: the page never computes FK or IK itself.

/** An API answer that was not 200: its HTTP status and the server's sentence. */
export class ApiError extends Error {
  constructor(status, message) {
    super(message);
    this.status = status;
  }
}

async function call(method, path, body) {
  const init = { method, headers: {} };
  if (body !== undefined) {
    init.headers['Content-Type'] = 'application/json';
    init.body = JSON.stringify(body);
  }
  let response;
  try {
    response = await fetch(path, init);
  } catch (e) {
    throw new ApiError(0, `cannot reach armkin serve (${e.message}); is it still running?`);
  }
  let data;
  try {
    data = await response.json();
  } catch {
    throw new ApiError(response.status, `${path}: the server answered ${response.status} without JSON`);
  }
  if (!response.ok) throw new ApiError(response.status, data.error ?? `${path}: HTTP ${response.status}`);
  return data;
}

/** GET /api/model: joints, limits, frames, units, reach. */
export const getModel = () => call('GET', 'api/model');

/** POST /api/fk: poses of every frame for joint values q (display units). */
export const postFk = (q) => call('POST', 'api/fk', { q });

/** POST /api/ik: every solution (all: true) for a target {target: [x, y, z], quaternion:
 *  [x, y, z, w] or rpy: [r, p, y] (both optional: position only)}; seed (optional) orders them. */
export const postIk = (request, seed) =>
  call('POST', 'api/ik', seed ? { ...request, all: true, seed } : { ...request, all: true });

/** GET /api/workspace: tool positions at `samples` random configurations within limits. */
export const getWorkspace = (samples) => call('GET', `api/workspace?samples=${samples}`);

/** GET /api/trajectory: {trajectory: the trajectory of serve --trajectory, or null}. */
export const getTrajectory = () => call('GET', 'api/trajectory');

/** POST /api/trajectory: {trajectory} planned through `request.to` (waypoints, display units)
 *  with the options of `armkin trajectory` (rate, profile, duration, vel, acc, jerk). */
export const postTrajectory = (request) => call('POST', 'api/trajectory', request);
