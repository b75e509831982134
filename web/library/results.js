// The search's results (the library's search JSON document) as a table:
// rank, clip, distance, score, frames, a small animated preview and a link
// to the existing viewer with the result aligned onto the query.

import { motion } from "/library/api.js";
import { animate, Preview } from "/library/preview.js";

const number = (value) => (value === null || value === undefined ? "" : Number(value).toPrecision(4));

// query: { clip: ID } or { file: File }; options: the search's JSON fields.
export function renderResults(table, report, query, options, openUpload) {
  const tbody = table.tBodies[0];
  tbody.replaceChildren();
  for (const r of report.results) {
    const row = document.createElement("tr");
    const cells = [r.rank, r.clip, number(r.distance), number(r.score), r.start_frame + "–" + r.end_frame];
    cells.forEach((value, i) => {
      const cell = document.createElement("td");
      cell.textContent = value;
      if (i !== 1) cell.className = "num";
      row.append(cell);
    });
    const previewCell = document.createElement("td");
    const canvas = document.createElement("canvas");
    canvas.className = "preview";
    canvas.width = 96;
    canvas.height = 72;
    canvas.setAttribute("role", "img");
    canvas.setAttribute("aria-label", "preview of " + r.clip);
    previewCell.append(canvas);
    row.append(previewCell);
    const viewCell = document.createElement("td");
    if (query.clip !== undefined) {
      const link = document.createElement("a");
      const params = new URLSearchParams({ clip: r.index_clip, query: query.clip });
      if (options.band !== undefined) params.set("band", options.band);
      if (options.by !== undefined) params.set("by", options.by);
      link.href = "/view?" + params;
      link.target = "_blank";
      link.rel = "noopener";
      link.className = "open";
      link.textContent = "open aligned";
      viewCell.append(link);
    } else {
      const button = document.createElement("button");
      button.type = "button";
      button.className = "open";
      button.textContent = "open aligned";
      button.addEventListener("click", () => openUpload(r.index_clip));
      viewCell.append(button);
    }
    row.append(viewCell);
    tbody.append(row);
    motion(r.index_clip)
      .then((clip) => animate(new Preview(canvas, clip)))
      .catch(() => { canvas.setAttribute("aria-label", "no preview: " + r.clip); });
  }
  table.hidden = false;
}
