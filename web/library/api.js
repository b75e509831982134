// The server's JSON API (docs/serve.md): every call goes to the page's own
// origin; errors come back as {"status", "error", "problems"?}.

export class ApiError extends Error {
  constructor(status, body) {
    super(body && body.error ? body.error : "HTTP " + status);
    this.status = status;
    this.problems = (body && body.problems) || [];
  }
}

async function parse(response) {
  let body = null;
  try { body = await response.json(); } catch { body = null; }
  if (!response.ok) throw new ApiError(response.status, body);
  return body;
}

export const health = () => fetch("/api/health").then(parse);

export function clips({ offset = 0, limit = 1000, q = "" } = {}) {
  const params = new URLSearchParams({ offset, limit });
  if (q) params.set("q", q);
  return fetch("/api/clips?" + params).then(parse);
}

// Every clip, page by page (the server gives at most 1000 at a time).
export async function allClips() {
  const first = await clips({ offset: 0 });
  const all = first.clips.slice();
  while (all.length < first.total) {
    const next = await clips({ offset: all.length });
    if (next.clips.length === 0) break;
    all.push(...next.clips);
  }
  return all;
}

export const motion = (id) => fetch("/api/clips/" + encodeURIComponent(id) + "/motion").then(parse);

// options: the search JSON without "clip" (null fields left out).
export function searchByClip(clip, options) {
  return fetch("/api/search", {
    method: "POST",
    headers: { "Content-Type": "application/json" },
    body: JSON.stringify({ clip, ...options }),
  }).then(parse);
}

export function searchByFile(file, options) {
  const form = new FormData();
  form.append("file", file, file.name);
  form.append("options", JSON.stringify(options));
  return fetch("/api/search", { method: "POST", body: form }).then(parse);
}
