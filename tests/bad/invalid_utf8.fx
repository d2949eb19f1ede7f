// cafÃ© is fine, but
float4 tint; // ÿ is not UTF-8
