// Functions and parameters, but nothing that says what to compile.
float4 tint;
float4 PS() : COLOR { return tint; }
