// Part of the include_error case.
float4 tint
float4 other;
