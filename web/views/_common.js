// Shared by the report views: the data the C++ writer embedded in the page.
export function reportData() {
  const node = document.getElementById('prehend-data');
  return JSON.parse(node.textContent);
}
