// The library as a table: name, frames, seconds, fps; filtered by name terms
// and, when every clip name splits into the same fields at "_" (labels in
// file names, e.g. dataset-2_walk_elderly_001), by each field with a few
// distinct values.

const MAX_LABEL_VALUES = 40;

// The label columns: [{ key: "label2", index: 1, values: [...] }].
export function labelColumns(clips) {
  if (clips.length < 2) return [];
  const parts = clips.map((c) => c.name.split("_"));
  const width = parts[0].length;
  if (width < 2 || !parts.every((p) => p.length === width)) return [];
  const columns = [];
  for (let i = 0; i < width; ++i) {
    const values = [...new Set(parts.map((p) => p[i]))].sort();
    if (values.length >= 2 && values.length <= MAX_LABEL_VALUES) {
      columns.push({ key: "label" + (i + 1), index: i, values });
    }
  }
  return columns;
}

export function matches(clip, q, labels, columns) {
  const name = clip.name.toLowerCase();
  const terms = q.toLowerCase().split(/\s+/).filter(Boolean);
  if (!terms.every((t) => name.includes(t))) return false;
  const parts = clip.name.split("_");
  return columns.every((c) => !labels[c.key] || parts[c.index] === labels[c.key]);
}

export function renderLabelFilters(container, columns, labels, onChange) {
  container.replaceChildren();
  for (const column of columns) {
    const label = document.createElement("label");
    label.textContent = "field " + (column.index + 1) + " ";
    const select = document.createElement("select");
    select.name = column.key;
    select.append(new Option("any", ""));
    for (const v of column.values) select.append(new Option(v, v));
    select.value = labels[column.key] || "";
    select.addEventListener("change", () => onChange(column.key, select.value));
    label.append(select);
    container.append(label);
  }
}

const fixed = (value, digits) => Number(value).toFixed(digits);
// Frame rates as people write them (30, 29.97, 119.88), never 30.000030000029998.
export const formatFps = (fps) => String(Number(Number(fps).toFixed(2)));

export function renderClips(tbody, clips, selected, onPick) {
  tbody.replaceChildren();
  const fragment = document.createDocumentFragment();
  for (const clip of clips) {
    const row = document.createElement("tr");
    row.tabIndex = 0;
    row.dataset.id = clip.id;
    row.setAttribute("aria-selected", String(clip.id === selected));
    const cells = [clip.name, clip.frames, fixed(clip.seconds, 2), formatFps(clip.fps)];
    cells.forEach((value, i) => {
      const cell = document.createElement("td");
      cell.textContent = value;
      if (i > 0) cell.className = "num";
      row.append(cell);
    });
    row.addEventListener("click", () => onPick(clip));
    row.addEventListener("keydown", (event) => {
      if (event.key === "Enter" || event.key === " ") { event.preventDefault(); onPick(clip); }
      if (event.key === "ArrowDown" && row.nextElementSibling) { event.preventDefault(); row.nextElementSibling.focus(); }
      if (event.key === "ArrowUp" && row.previousElementSibling) { event.preventDefault(); row.previousElementSibling.focus(); }
    });
    fragment.append(row);
  }
  tbody.append(fragment);
}
