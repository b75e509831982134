// The search options form <-> the API's option fields (the library checks
// their values; the server's 400 names the field, shown here).

export function fillRerank(select, metrics) {
  for (const name of metrics) select.append(new Option(name, name));
}

export function setOptions(form, options) {
  form.k.value = options.k ?? "10";
  form.by.value = options.by ?? "angular";
  form.band.value = options.band ?? "";
  form.rerank.value = options.rerank ?? "";
  form.shortlist.value = options.shortlist ?? "";
  form.subsequence.checked = Boolean(options.subsequence);
}

// The form as the API's JSON fields (empty inputs left out: the defaults).
export function readOptions(form) {
  const options = {};
  if (form.k.value !== "") options.k = Number(form.k.value);
  options.by = form.by.value;
  if (form.band.value !== "") options.band = Number(form.band.value);
  if (form.rerank.value !== "") options.rerank = form.rerank.value;
  if (form.shortlist.value !== "") options.shortlist = Number(form.shortlist.value);
  if (form.subsequence.checked) options.subsequence = true;
  return options;
}
