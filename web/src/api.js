// Every call the page makes to the server (docs/designer.md, "HTTP API").

async function request(method, path, body) {
  const init = { method, headers: {} };
  if (body !== undefined) {
    init.headers['Content-Type'] = 'application/json';
    init.body = JSON.stringify(body);
  }
  const res = await fetch(path, init);
  return res;
}

async function json(method, path, body) {
  const res = await request(method, path, body);
  const data = await res.json();
  if (!res.ok) {
    const e = new Error(data.error ? data.error.message : `HTTP ${res.status}`);
    e.status = res.status;
    e.path = data.error && data.error.path;
    throw e;
  }
  return data;
}

export const builtins = () => json('GET', '/api/builtins');
export const builtinConfig = (name) => json('GET', `/api/config/${encodeURIComponent(name)}`);
/** The panel's data: validity, model, authority, conflicts, free sites (the body is the configuration). */
export const evaluate = (config) => json('POST', '/api/evaluate', config);
export const structure = (config, loadCase) => json('POST', '/api/structure', { config, load_case: loadCase });
export const optimize = (body) => json('POST', '/api/optimize', body);
export const job = (id) => json('GET', `/api/jobs/${id}`);
export const cancelJob = (id) => json('DELETE', `/api/jobs/${id}`);

/** Server-sent progress of a job: onEvent(status, finished) until the `done` event. */
export function jobEvents(id, onEvent) {
  const es = new EventSource(`/api/jobs/${id}/events`);
  es.addEventListener('progress', (e) => onEvent(JSON.parse(e.data), false));
  es.addEventListener('done', (e) => {
    es.close();
    onEvent(JSON.parse(e.data), true);
  });
  es.addEventListener('gone', () => es.close());
  return es;
}

/** An export as a Blob with the server's download name. */
export async function exportFile(config, format) {
  const res = await request('POST', `/api/export/${format}`, { config });
  if (!res.ok) {
    const data = await res.json();
    throw new Error(data.error ? data.error.message : `HTTP ${res.status}`);
  }
  const cd = res.headers.get('Content-Disposition') || '';
  const m = /filename="([^"]+)"/.exec(cd);
  return { blob: await res.blob(), filename: m ? m[1] : `vehicle.${format}` };
}

export const EXPORT_FORMATS = ['ardupilot-lua', 'ardupilot-params', 'px4-params', 'urdf', 'gltf', 'mjcf', 'sdf'];
