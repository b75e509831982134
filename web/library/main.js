// The library page of `motionsim serve`: the clips, a search by clip or by
// a dropped file, the results with previews, each openable in the viewer.

import * as api from "/library/api.js";
import { labelColumns, matches, renderClips, renderLabelFilters } from "/library/clip_list.js";
import { renderResults } from "/library/results.js";
import { fillRerank, readOptions, setOptions } from "/library/search_form.js";
import { readState, writeState } from "/library/state.js";

const $ = (id) => document.getElementById(id);
const page = { clips: [], columns: [], state: readState(), file: null };

function setStatus(text, error = false) {
  $("status").textContent = text;
  $("status").classList.toggle("error", error);
}

function showClips() {
  const { q, labels, clip } = page.state;
  const shown = page.clips.filter((c) => matches(c, q, labels, page.columns));
  $("clip-count").textContent = shown.length + " of " + page.clips.length + " clips";
  renderClips($("clips").tBodies[0], shown, clip, pickClip);
}

function setQuery(text) {
  $("query-name").textContent = text;
  $("search-button").disabled = false;
}

function pickClip(clip) {
  page.file = null;
  page.state.clip = clip.id;
  setQuery(clip.name);
  for (const row of $("clips").tBodies[0].rows) row.setAttribute("aria-selected", String(Number(row.dataset.id) === clip.id));
  search();
}

function pickFile(file) {
  page.file = file;
  page.state.clip = null;
  setQuery(file.name + " (uploaded)");
  search();
}

async function search() {
  const options = readOptions($("search-form"));
  page.state.options = options;
  writeState(page.state);
  const query = page.file ? { file: page.file } : { clip: page.state.clip };
  if (!page.file && page.state.clip === null) return;
  setStatus("searching…");
  const started = performance.now();
  try {
    const report = page.file ? await api.searchByFile(page.file, options)
                             : await api.searchByClip(page.state.clip, options);
    const ms = Math.round(performance.now() - started);
    const excluded = report.excluded ? " (" + report.excluded + " itself left out)" : "";
    setStatus(report.results.length + " results of " + report.stats.candidates + " candidates in " + ms + " ms" + excluded);
    renderResults($("results"), report, query, options, openUpload);
  } catch (error) {
    $("results").hidden = true;
    setStatus(error.message, true);
  }
}

// The viewer for a result of an uploaded query: the file posted again with
// the result's id, the page opened in a new tab (the server keeps nothing).
function openUpload(clip) {
  const form = $("view-upload");
  const transfer = new DataTransfer();
  transfer.items.add(page.file);
  form.file.files = transfer.files;
  form.clip.value = String(clip);
  const options = readOptions($("search-form"));
  const alignment = {};
  if (options.band !== undefined) alignment.band = options.band;
  if (options.by !== undefined) alignment.by = options.by;
  form.options.value = JSON.stringify(alignment);
  form.submit();
}

function wireDrop() {
  const zone = $("drop-zone");
  zone.addEventListener("dragover", (event) => { event.preventDefault(); zone.classList.add("over"); });
  zone.addEventListener("dragleave", () => zone.classList.remove("over"));
  zone.addEventListener("drop", (event) => {
    event.preventDefault();
    zone.classList.remove("over");
    const file = event.dataTransfer.files[0];
    if (file) pickFile(file);
  });
  zone.addEventListener("keydown", (event) => {
    if (event.key === "Enter" || event.key === " ") { event.preventDefault(); $("file-input").click(); }
  });
  $("file-input").addEventListener("change", (event) => { if (event.target.files[0]) pickFile(event.target.files[0]); });
  // A file dropped anywhere else on the page must not navigate away from it.
  window.addEventListener("dragover", (event) => event.preventDefault());
  window.addEventListener("drop", (event) => event.preventDefault());
}

async function start() {
  const form = $("search-form");
  wireDrop();
  form.addEventListener("submit", (event) => { event.preventDefault(); search(); });
  $("filter-name").value = page.state.q;
  $("filter-name").addEventListener("input", () => {
    page.state.q = $("filter-name").value;
    writeState(page.state);
    showClips();
  });
  try {
    const [health, clips] = await Promise.all([api.health(), api.allClips()]);
    fillRerank(form.rerank, health.rerank_metrics || []);
    setOptions(form, page.state.options);
    page.clips = clips;
    page.columns = labelColumns(clips);
    renderLabelFilters($("label-filters"), page.columns, page.state.labels, (key, value) => {
      page.state.labels[key] = value;
      writeState(page.state);
      showClips();
    });
    $("library-summary").textContent = clips.length + " clips · joints: " + health.joints.join(", ");
    showClips();
    const clip = page.clips.find((c) => c.id === page.state.clip);
    if (clip) {
      setQuery(clip.name);
      search();
    }
  } catch (error) {
    $("library-summary").textContent = "cannot load the library: " + error.message;
  }
}

start();
