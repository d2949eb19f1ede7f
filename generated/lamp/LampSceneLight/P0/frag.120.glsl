#version 120

uniform vec4 Globals[16];
uniform sampler2D smp0;

varying vec2 v_TEXCOORD0;
varying vec4 v_TEXCOORD1;
varying vec3 v_TEXCOORD2;

void main()
{
    vec3 _233 = v_TEXCOORD1.xyz - Globals[8].xyz;
    vec4 _249 = texture2D(smp0, v_TEXCOORD0);
    gl_FragData[0] = ((_249 * (dot(v_TEXCOORD2, normalize(_233)) * (1.0 - clamp(pow(length(_233), Globals[9].w) * Globals[10].x, 0.0, 1.0)))) * Globals[11] + ((Globals[12] * 0.5) * _249)) + vec4((Globals[13].xyz * texture2D(smp0, v_TEXCOORD0).xyz) * (0.5 * dot(normalize(v_TEXCOORD2), normalize(Globals[14].xyz)) + 0.5), 0.0);
}

