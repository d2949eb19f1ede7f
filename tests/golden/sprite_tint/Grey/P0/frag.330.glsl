#version 330

uniform sampler2D TextureSampler;

in vec4 v_COLOR0;
in vec2 v_TEXCOORD0;
layout(location = 0) out vec4 o_COLOR0;

void main()
{
    vec4 _112 = texture(TextureSampler, v_TEXCOORD0) * v_COLOR0;
    float _115 = dot(_112.xyz, vec3(0.2989999949932098388671875, 0.58700001239776611328125, 0.114000000059604644775390625));
    o_COLOR0 = vec4(_115, _115, _115, _112.w);
}

