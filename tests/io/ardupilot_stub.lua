-- Stub of the ArduPilot scripting bindings used by frame scripts (MotorsMatrix, Motors_6DoF,
-- motors, gcs). It checks names, argument counts and ranges, runs the script given as arg[1],
-- then checks that every motor 0..n-1 was defined exactly once and init(n) was called.
-- Prints "OK <class> <n>" on success; errors (non-zero exit) otherwise. With DODECA_STUB_FACTORS
-- set, first one line per motor: "FACTORS <i> <roll> <pitch> <yaw> <throttle> <forward> <right>"
-- (forward and right 0 for MotorsMatrix), as the frame handed them to ArduPilot.

local added, throttle, init_n, class = {}, {}, nil, nil
local factors = {}

local function check_number(x, lo, hi, what)
  if type(x) ~= "number" then error(what .. " is not a number", 3) end
  if x ~= x or x < lo or x > hi then error(what .. " out of range: " .. tostring(x), 3) end
end

local function check_motor(num, what)
  if math.type(num) ~= "integer" then error(what .. ": motor number must be an integer", 3) end
  if num < 0 or num > 31 then error(what .. ": motor number out of range: " .. num, 3) end
end

local function use_class(c)
  if class ~= nil and class ~= c then error("mixes MotorsMatrix and Motors_6DoF", 3) end
  class = c
end

MotorsMatrix = {}
function MotorsMatrix:add_motor_raw(...)
  local a = table.pack(...)
  if a.n ~= 5 then error("add_motor_raw expects 5 arguments, got " .. a.n, 2) end
  use_class("MotorsMatrix")
  check_motor(a[1], "add_motor_raw")
  if added[a[1]] then error("motor " .. a[1] .. " added twice", 2) end
  check_number(a[2], -1, 1, "roll factor")
  check_number(a[3], -1, 1, "pitch factor")
  check_number(a[4], -1, 1, "yaw factor")
  if math.type(a[5]) ~= "integer" or a[5] < 1 then error("testing order must be a positive integer", 2) end
  added[a[1]] = true
  factors[a[1]] = {a[2], a[3], a[4], 0, 0, 0}
end
function MotorsMatrix:set_throttle_factor(...)
  local a = table.pack(...)
  if a.n ~= 2 then error("set_throttle_factor expects 2 arguments, got " .. a.n, 2) end
  check_motor(a[1], "set_throttle_factor")
  if not added[a[1]] then error("set_throttle_factor before add_motor_raw for motor " .. a[1], 2) end
  check_number(a[2], 0, 1, "throttle factor")
  throttle[a[1]] = a[2]
  factors[a[1]][4] = a[2]
  return true
end
function MotorsMatrix:init(...)
  local a = table.pack(...)
  if a.n ~= 1 then error("init expects 1 argument, got " .. a.n, 2) end
  use_class("MotorsMatrix")
  init_n = a[1]
  return true
end

Motors_6DoF = {}
function Motors_6DoF:add_motor(...)
  local a = table.pack(...)
  if a.n ~= 9 then error("Motors_6DoF:add_motor expects 9 arguments, got " .. a.n, 2) end
  use_class("Motors_6DoF")
  check_motor(a[1], "add_motor")
  if added[a[1]] then error("motor " .. a[1] .. " added twice", 2) end
  check_number(a[2], -1, 1, "roll factor")
  check_number(a[3], -1, 1, "pitch factor")
  check_number(a[4], -1, 1, "yaw factor")
  check_number(a[5], -1, 1, "throttle factor")
  check_number(a[6], -1, 1, "forward factor")
  check_number(a[7], -1, 1, "right factor")
  if type(a[8]) ~= "boolean" then error("reversible must be a boolean", 2) end
  if math.type(a[9]) ~= "integer" or a[9] < 1 then error("testing order must be a positive integer", 2) end
  added[a[1]] = true
  throttle[a[1]] = a[5]
  factors[a[1]] = {a[2], a[3], a[4], a[5], a[6], a[7]}
end
function Motors_6DoF:init(...)
  local a = table.pack(...)
  if a.n ~= 1 then error("init expects 1 argument, got " .. a.n, 2) end
  use_class("Motors_6DoF")
  init_n = a[1]
  return true
end

motors = {}
function motors:set_frame_string(...)
  local a = table.pack(...)
  if a.n ~= 1 or type(a[1]) ~= "string" then error("set_frame_string expects one string", 2) end
end
gcs = {}
function gcs:send_text(sev, text) end

dofile(arg[1])

if init_n == nil then error("init was never called") end
for i = 0, init_n - 1 do
  if not added[i] then error("motor " .. i .. " was not added") end
  if throttle[i] == nil then error("motor " .. i .. " has no throttle factor") end
end
for k, _ in pairs(added) do
  if k >= init_n then error("motor " .. k .. " beyond init(" .. init_n .. ")") end
end
if os.getenv("DODECA_STUB_FACTORS") then
  for i = 0, init_n - 1 do
    local f = factors[i]
    print(string.format("FACTORS %d %.17g %.17g %.17g %.17g %.17g %.17g", i, f[1], f[2], f[3], f[4], f[5], f[6]))
  end
end
print("OK " .. class .. " " .. init_n)
