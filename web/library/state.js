// The page's state in its URL (?q=&label1=&clip=&k=&by=&band=&rerank=
// &shortlist=&sub=1), so a search can be bookmarked and shared. A dropped
// file is not in the URL (the server keeps nothing of it).

const OPTION_KEYS = ["k", "by", "band", "rerank", "shortlist"];

export function readState(search = window.location.search) {
  const params = new URLSearchParams(search);
  const state = { q: params.get("q") || "", labels: {}, clip: null, options: {} };
  for (const [key, value] of params) {
    if (/^label\d+$/.test(key)) state.labels[key] = value;
  }
  const clip = params.get("clip");
  if (clip !== null && /^\d+$/.test(clip)) state.clip = Number(clip);
  for (const key of OPTION_KEYS) if (params.has(key)) state.options[key] = params.get(key);
  if (params.get("sub") === "1") state.options.subsequence = true;
  return state;
}

export function writeState(state) {
  const params = new URLSearchParams();
  if (state.q) params.set("q", state.q);
  for (const [key, value] of Object.entries(state.labels)) if (value) params.set(key, value);
  if (state.clip !== null && state.clip !== undefined) params.set("clip", String(state.clip));
  for (const key of OPTION_KEYS) {
    const value = state.options[key];
    if (value !== undefined && value !== null && value !== "") params.set(key, String(value));
  }
  if (state.options.subsequence) params.set("sub", "1");
  const text = params.toString();
  window.history.replaceState(null, "", text ? "?" + text : window.location.pathname);
}
