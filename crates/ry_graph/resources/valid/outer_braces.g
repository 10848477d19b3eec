# a whole file may be wrapped in one pair of braces
{
  world: {}
  table (world): { size: [2 2 .1] }
}
